//! `ephem`: geocentric Sun and Moon positions at given UTC epochs, as
//! `smartdust ephem --epoch ... --json`.

use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyString;

use smartdust::astro::ephem::SunEphemeris;
use smartdust::astro::time::{parse_epoch_utc, Epoch};
use smartdust::error::CaseError;
use smartdust::report::ephem::{EphemFrame, EphemReport};

use crate::errors::{Failure, IntoPyResult};
use crate::solve::report_dict;

/// An epoch given from Python as the ISO text `parse_epoch_utc` reads: a `str` as it is,
/// a `datetime` or `date` (or anything with `isoformat()`, e.g. a pandas `Timestamp`) by
/// its ISO form (a naive one is UTC, as a string without a designator is), a NumPy `datetime64`
/// by `str()` (NumPy's are UTC).
fn epoch_text(x: &Bound<'_, PyAny>, field: &str) -> PyResult<String> {
    if let Ok(s) = x.cast::<PyString>() {
        return s.extract();
    }
    let ty = x.get_type().name()?.to_string();
    if ty == "datetime64" {
        return x.str()?.extract();
    }
    if x.hasattr("isoformat")? {
        return x.call_method0("isoformat")?.extract();
    }
    Err(Failure::from(CaseError::invalid(
        field,
        format!(
            "a {ty} is not an epoch: give an ISO-8601 UTC string, a datetime or a numpy.datetime64"
        ),
    ))
    .into_pyerr(x.py(), None))
}

/// The epochs argument: one epoch, or an iterable (list, tuple, NumPy array) of them.
fn epochs_of(py: Python<'_>, epochs: &Bound<'_, PyAny>) -> PyResult<Vec<Epoch>> {
    let single = epochs.is_instance_of::<PyString>()
        || epochs.hasattr("isoformat")?
        || epochs.get_type().name()? == "datetime64";
    let items: Vec<Bound<'_, PyAny>> = if single {
        vec![epochs.clone()]
    } else {
        epochs.try_iter()?.collect::<PyResult<_>>()?
    };
    if items.is_empty() {
        return Err(Failure::from(CaseError::invalid(
            "epochs",
            "no epoch given: give at least one",
        ))
        .into_pyerr(py, None));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let field = format!("epochs[{i}]");
            let text = epoch_text(x, &field)?;
            parse_epoch_utc(&field, &text).py_err(py)
        })
        .collect()
}

/// Geocentric Sun and Moon positions at UTC epochs, as ``smartdust ephem --json``.
///
/// ``epochs``: one epoch or a sequence (list, tuple, NumPy array) of them, each an
/// ISO-8601 UTC string (``"2018-03-20T16:15:00Z"``; a ``±HH:MM`` offset is converted, no
/// designator means UTC), a ``datetime`` (a naive one is taken as UTC) or a
/// ``numpy.datetime64``. ``frame``: ``"eme2000"`` (default) or ``"ecliptic_j2000"``;
/// ``sun``: ``"analytic"`` (Meeus ch. 25, default) or ``"two_body"`` (seed 003's fixed
/// ellipse). Bad input raises :class:`BadInput` naming ``epochs[i]``, ``frame`` or ``sun``.
#[pyfunction]
#[pyo3(name = "ephem", signature = (epochs, *, frame = "eme2000", sun = "analytic"))]
pub fn py_ephem(
    py: Python<'_>,
    epochs: &Bound<'_, PyAny>,
    frame: &str,
    sun: &str,
) -> PyResult<PyEphemeris> {
    let frame = match frame {
        "eme2000" => EphemFrame::Eme2000,
        "ecliptic_j2000" => EphemFrame::EclipticJ2000,
        other => {
            return Err(Failure::from(CaseError::invalid(
                "frame",
                format!("unknown frame {other:?}: must be eme2000 | ecliptic_j2000"),
            ))
            .into_pyerr(py, None))
        }
    };
    let sun = match sun {
        "analytic" => SunEphemeris::Analytic,
        "two_body" => SunEphemeris::TwoBody,
        other => {
            return Err(Failure::from(CaseError::invalid(
                "sun",
                format!("unknown Sun ephemeris {other:?}: must be analytic | two_body"),
            ))
            .into_pyerr(py, None))
        }
    };
    let epochs = epochs_of(py, epochs)?;
    // Microseconds per epoch: no GIL release needed.
    Ok(PyEphemeris {
        report: EphemReport::new(&epochs, frame, sun),
    })
}

/// Sun and Moon positions (km, geocentric, geometric) in one inertial frame.
#[pyclass(name = "Ephemeris", module = "smartdust", frozen)]
pub struct PyEphemeris {
    report: EphemReport,
}

fn rows3<'py>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; 3]>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = rows.len();
    let a = Array2::from_shape_vec((n, 3), rows.flatten().collect())
        .map_err(|e| Failure::Other(e.to_string()).into_pyerr(py, None))?;
    Ok(PyArray2::from_owned_array(py, a))
}

#[pymethods]
impl PyEphemeris {
    /// ``eme2000`` or ``ecliptic_j2000``: the frame of ``sun_km`` and ``moon_km``.
    #[getter]
    fn frame(&self) -> &'static str {
        self.report.frame
    }
    /// The epochs, ISO-8601 UTC as the CLI prints them (``str`` array).
    #[getter]
    fn epoch<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<&str> = self.report.rows.iter().map(|r| r.epoch.as_str()).collect();
        py.import("numpy")?.call_method1("array", (v,))
    }
    /// Geocentric Sun positions, km, shape ``(n, 3)``.
    #[getter]
    fn sun_km<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.report.rows.iter().map(|r| r.sun_km))
    }
    /// Geocentric Moon positions, km, shape ``(n, 3)``.
    #[getter]
    fn moon_km<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows3(py, self.report.rows.iter().map(|r| r.moon_km))
    }
    /// ``|sun_km|`` in astronomical units, shape ``(n,)``.
    #[getter]
    fn sun_distance_au<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(
            py,
            self.report.rows.iter().map(|r| r.sun_distance_au).collect(),
        )
    }
    /// ``|moon_km|``, km, shape ``(n,)``.
    #[getter]
    fn moon_distance_km<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(
            py,
            self.report
                .rows
                .iter()
                .map(|r| r.moon_distance_km)
                .collect(),
        )
    }
    /// The series and rotations used (``sun``, ``moon``, ``frame_of_date_to_j2000``,
    /// ``positions``).
    #[getter]
    fn model(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report.model)
    }
    /// The dict ``smartdust ephem --json`` prints.
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        report_dict(py, &self.report)
    }
    fn __len__(&self) -> usize {
        self.report.rows.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Ephemeris(frame={:?}, epochs={})",
            self.report.frame,
            self.report.rows.len()
        )
    }
}
