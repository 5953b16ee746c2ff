//! `load_case` and the `Case` class: a validated case file, as the CLI reads it.

use std::path::PathBuf;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use smartdust::case::Case;
use smartdust::fly::FlyCase;
use smartdust::mission::MissionCase;

use crate::convert::{json_to_py, py_to_toml};
use crate::errors::{Failure, IntoPyResult};
use crate::fly::PyFlyCase;
use crate::mission::PyMissionCase;

/// A validated case: orbit, thrust model, problem, dynamics, constants, solver settings.
///
/// Made by :func:`smartdust.load_case`; immutable. ``solve()`` solves its problem.
#[pyclass(name = "Case", module = "smartdust", frozen)]
#[derive(Clone)]
pub struct PyCase {
    pub case: Case,
    /// Where it came from (the file path, ``<string>`` or ``<dict>``).
    #[pyo3(get)]
    pub source: String,
}

/// What a case file is, as the command line reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseKind {
    /// `smartdust solve` and the planar commands (src/case.rs): no `epoch`.
    Planar,
    /// `smartdust fly` (src/fly/case.rs): an `epoch`, an `[orbit]`, no `[thrust]`.
    Fly,
    /// `smartdust mission` (src/mission/case.rs): an `epoch` and a `[thrust]` table.
    Mission,
}

impl CaseKind {
    pub fn name(self) -> &'static str {
        match self {
            CaseKind::Planar => "planar",
            CaseKind::Fly => "fly",
            CaseKind::Mission => "mission",
        }
    }

    fn parse(py: Python<'_>, s: &str) -> PyResult<Self> {
        match s {
            "planar" => Ok(CaseKind::Planar),
            "fly" => Ok(CaseKind::Fly),
            "mission" => Ok(CaseKind::Mission),
            other => Err(Failure::BadInput {
                message: format!(
                    "kind = {other:?} is not a case kind: must be planar | fly | mission"
                ),
                field: Some("kind".into()),
            }
            .into_pyerr(py, None)),
        }
    }

    /// The kind of a case's top-level table: an `epoch` makes it an Earth-orbit case,
    /// a `[thrust]` table among those a mission.
    fn of_table(t: &toml::Table) -> Self {
        match (t.contains_key("epoch"), t.contains_key("thrust")) {
            (false, _) => CaseKind::Planar,
            (true, false) => CaseKind::Fly,
            (true, true) => CaseKind::Mission,
        }
    }

    /// The kind of case text; text that is not TOML goes to the planar loader, whose
    /// error says where it fails.
    fn of_text(text: &str) -> Self {
        toml::from_str::<toml::Table>(text).map_or(CaseKind::Planar, |t| Self::of_table(&t))
    }
}

/// A loaded case of any kind.
pub enum Loaded {
    Planar(PyCase),
    Fly(Box<PyFlyCase>),
    Mission(PyMissionCase),
}

/// Where a case comes from.
enum Source {
    Text { text: String, label: &'static str },
    Path(PathBuf),
}

/// Reads and validates `source` as `kind` (detected from its tables when `None`).
pub fn load_any(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    kind: Option<CaseKind>,
) -> PyResult<Loaded> {
    let src = if let Ok(d) = source.cast::<PyDict>() {
        let table = py_to_toml(d.as_any(), "")?;
        let text = toml::to_string(&table).map_err(|e| {
            Failure::BadInput {
                message: format!("case dict: {e}"),
                field: None,
            }
            .into_pyerr(py, None)
        })?;
        Source::Text {
            text,
            label: "<dict>",
        }
    } else {
        match source.cast::<PyString>() {
            Ok(s) if s.extract::<String>()?.contains(['\n', '=']) => Source::Text {
                text: s.extract()?,
                label: "<string>",
            },
            _ => Source::Path(source.extract().map_err(|_| {
                PyTypeError::new_err("load_case takes a path, TOML text or a dict")
            })?),
        }
    };
    let kind = kind.unwrap_or_else(|| match &src {
        Source::Text { text, .. } => CaseKind::of_text(text),
        // A file that cannot be read goes to the planar loader, which names the path.
        Source::Path(p) => {
            std::fs::read_to_string(p).map_or(CaseKind::Planar, |t| CaseKind::of_text(&t))
        }
    });
    let source_name = match &src {
        Source::Text { label, .. } => label.to_string(),
        Source::Path(p) => p.display().to_string(),
    };
    Ok(match (kind, src) {
        (CaseKind::Planar, Source::Text { text, label }) => Loaded::Planar(PyCase {
            case: Case::from_toml_str(&text, label).py_err(py)?,
            source: source_name,
        }),
        (CaseKind::Planar, Source::Path(p)) => Loaded::Planar(PyCase {
            case: Case::from_path(&p).py_err(py)?,
            source: source_name,
        }),
        (CaseKind::Fly, Source::Text { text, label }) => Loaded::Fly(Box::new(PyFlyCase {
            case: FlyCase::from_toml_str(&text, label).py_err(py)?,
            source: source_name,
        })),
        (CaseKind::Fly, Source::Path(p)) => Loaded::Fly(Box::new(PyFlyCase {
            case: FlyCase::from_path(&p).py_err(py)?,
            source: source_name,
        })),
        (CaseKind::Mission, Source::Text { text, label }) => Loaded::Mission(PyMissionCase {
            case: MissionCase::from_toml_str(&text, label).py_err(py)?,
            source: source_name,
        }),
        (CaseKind::Mission, Source::Path(p)) => Loaded::Mission(PyMissionCase {
            case: MissionCase::from_path(&p).py_err(py)?,
            source: source_name,
        }),
    })
}

/// Reads and validates a case: a path (``str`` or ``os.PathLike``) to a TOML case file,
/// TOML text, or a dict with the same tables.
///
/// A ``str`` is read as TOML text when it contains a newline or ``=``, else as a path.
///
/// The kind of case is read from its tables, as the command that takes it expects them
/// (``kind`` forces one):
///
/// - no top-level ``epoch``: a planar :class:`Case` (``smartdust solve``, ``propagate``,
///   ``region``; ``kind="planar"``);
/// - an ``epoch`` and no ``[thrust]`` table: a 3D :class:`FlyCase` (``smartdust fly``,
///   :func:`smartdust.fly`; ``kind="fly"``);
/// - an ``epoch`` and a ``[thrust]`` table: a :class:`MissionCase` (``smartdust mission``,
///   :func:`smartdust.mission`; ``kind="mission"``).
///
/// Each has ``.kind`` (``"planar"``, ``"fly"``, ``"mission"``). Validation is the command
/// line's: unknown keys, missing fields and out-of-bound values raise
/// :class:`smartdust.BadInput` with the CLI's one-line message naming the field and the
/// bound (``thrust.n = 2.5 is out of bounds: must be in [1, 2]``); with ``kind`` given,
/// exactly the message of the command that reads that kind.
#[pyfunction]
#[pyo3(signature = (source, *, kind = None))]
pub fn load_case(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    kind: Option<String>,
) -> PyResult<Py<PyAny>> {
    let kind = kind.map(|k| CaseKind::parse(py, &k)).transpose()?;
    Ok(match load_any(py, source, kind)? {
        Loaded::Planar(c) => Py::new(py, c)?.into_any(),
        Loaded::Fly(c) => Py::new(py, *c)?.into_any(),
        Loaded::Mission(c) => Py::new(py, c)?.into_any(),
    })
}

impl PyCase {
    /// This case with `[solver]` keys overridden (validated as in a case file).
    pub fn with_solver(
        &self,
        py: Python<'_>,
        integrator: Option<String>,
        rtol: Option<f64>,
        atol: Option<f64>,
        max_iterations: Option<i64>,
    ) -> PyResult<Case> {
        let mut case = self.case.clone();
        case.solver = case
            .solver
            .overridden(rtol, atol, integrator, max_iterations)
            .py_err(py)?;
        Ok(case)
    }
}

#[pymethods]
impl PyCase {
    /// ``"planar"`` (a :class:`FlyCase` has ``"fly"``, a :class:`MissionCase`
    /// ``"mission"``).
    #[getter]
    fn kind(&self) -> &'static str {
        CaseKind::Planar.name()
    }
    /// The case's ``name`` (the source when it has none).
    #[getter]
    fn name(&self) -> &str {
        &self.case.name
    }
    /// ``min_on_time``, ``min_a_pmin``, ``max_a_pmin`` or ``min_a_c``.
    #[getter]
    fn problem(&self) -> &'static str {
        self.case.problem.name()
    }
    /// ``spsd``, ``sun_pointing_sail``, ``panel_sail`` or ``steered_sail``.
    #[getter]
    fn thrust_model(&self) -> &'static str {
        self.case.model.name()
    }
    /// ``paper`` or ``exact``.
    #[getter]
    fn dynamics(&self) -> &'static str {
        self.case.dynamics.name()
    }
    /// ``n = a_pmax / a_pmin`` of the (equivalent) smart dust.
    #[getter]
    fn n(&self) -> f64 {
        self.case.thrust.n
    }
    /// ``a_pmin`` of the (equivalent) smart dust in mm/s², or None (a min/max a_pmin case
    /// without a first guess).
    #[getter]
    fn a_pmin_mm_s2(&self) -> Option<f64> {
        self.case.thrust.a_pmin_mm_s2
    }
    /// Semimajor axis of the design orbit, km.
    #[getter]
    fn a0_km(&self) -> f64 {
        self.case.orbit.a0_km
    }
    /// Eccentricity of the design orbit.
    #[getter]
    fn e0(&self) -> f64 {
        self.case.orbit.e0
    }
    /// Solves the case's optimal-control problem from a cold start, as ``smartdust solve``:
    /// a :class:`Solution` (a :class:`SteeredSolution` for a ``steered_sail`` case).
    ///
    /// ``integrator`` (``"adams"`` or ``"dop853"``), ``rtol``, ``atol`` and
    /// ``max_iterations`` override the case's ``[solver]`` table and are validated like it
    /// (errors name ``solver.rtol`` and the bound). The GIL is released while solving;
    /// Ctrl-C is honoured when the solve returns (one solve takes 10 ms to 1 s).
    ///
    /// Raises :class:`smartdust.NotConverged` (with the unconverged solution as its
    /// ``solution``) unless ``check=False``; :class:`smartdust.BadInput` for a case the
    /// solver refuses (an ``a_pmin`` outside ``[a*/n, a*]`` names the interval);
    /// :class:`smartdust.IntegratorFailure` when the integration breaks down.
    #[pyo3(signature = (*, integrator = None, rtol = None, atol = None, max_iterations = None, check = true))]
    fn solve(
        &self,
        py: Python<'_>,
        integrator: Option<String>,
        rtol: Option<f64>,
        atol: Option<f64>,
        max_iterations: Option<i64>,
        check: bool,
    ) -> PyResult<Py<PyAny>> {
        let case = self.with_solver(py, integrator, rtol, atol, max_iterations)?;
        crate::solve::solve(py, case, check)
    }

    /// The validated case as a dict (every number in the units of its key).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let v = serde_json::to_value(&self.case)
            .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
        json_to_py(py, &v)
    }
    fn __repr__(&self) -> String {
        format!(
            "Case(name={:?}, problem={:?}, thrust_model={:?}, n={}, a_pmin_mm_s2={}, dynamics={:?})",
            self.case.name,
            self.case.problem.name(),
            self.case.model.name(),
            self.case.thrust.n,
            self.case
                .thrust
                .a_pmin_mm_s2
                .map_or("None".to_string(), |a| a.to_string()),
            self.case.dynamics.name()
        )
    }
}
