//! Dense output of a whole integration: one polynomial piece per accepted step.
//!
//! An [`Adams`](super::Adams) piece stores what Shampine & Gordon's INTRP needs for that
//! step (the base point `x_n`, `y_n`, the spacings `ψ_1 … ψ_{k}` and the modified divided
//! differences `φ_1 … φ_{k+1}`), so evaluating it later gives bit for bit what the stepper's
//! own [`Stepper::interpolate`](super::Stepper::interpolate) gave right after that step: the
//! interpolant of the method's order. A [`Dop853`](super::Dop853) piece is the cubic
//! Hermite interpolant of the step ends (values and derivatives; order 3, because
//! `ode_solvers` keeps DOP853's 7th-order continuous extension private).

/// What one piece's polynomial is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// INTRP at order `ki − 1` about `t_base`; data: `y_base` (dim), `ψ[0..ki]`, `φ` (ki·dim).
    Adams { t_base: f64, ki: usize },
    /// Cubic Hermite on `[t0, t1]`; data: `y0, f0, y1, f1` (4·dim).
    Hermite { t0: f64, t1: f64 },
}

/// One accepted step: valid on `[lo, hi]` (in the direction of integration).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    lo: f64,
    hi: f64,
    kind: Kind,
    off: usize,
    /// Offset of the exact state at `lo` when the piece starts a (re)started integration.
    start: Option<usize>,
}

/// Piecewise-polynomial dense output of an integration, one piece per accepted step, in
/// the order the steps were taken (forward or backward in `t`).
///
/// Evaluation at a step end uses the step that ends there, so it returns the state the
/// stepper accepted there, bit for bit. Where a (re)started integration begins (the
/// initial point, and the point of a state jump) the exact start state is stored:
/// evaluation there returns it, so at a jump it gives the state *after* the jump.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenseOutput {
    dim: usize,
    pieces: Vec<Piece>,
    data: Vec<f64>,
    /// Exact start state stored for the next piece pushed (set at a (re)start).
    pending_start: Option<usize>,
}

/// S&G INTRP: the interpolating polynomial of one Adams step at `t`.
///
/// `psi[j − 1]` for `j = 2..=ki` are the spacings, `phi` holds columns `1..=ki` of the
/// modified divided differences (column `j` at `phi[(j−1)·dim..j·dim]`).
#[allow(clippy::too_many_arguments)] // the INTRP data, kept apart from the stepper
pub(crate) fn adams_intrp(
    dim: usize,
    t_base: f64,
    y_base: &[f64],
    psi: &[f64],
    phi: &[f64],
    ki: usize,
    t: f64,
    out: &mut [f64],
) {
    /// Orders up to 13 plus the padding of the recurrence.
    const N: usize = 16;
    let hi = t - t_base;
    let mut g = [0.0; N];
    let mut w = [0.0; N];
    let mut rho = [0.0; N];
    g[1] = 1.0;
    rho[1] = 1.0;
    for (i, wi) in w.iter_mut().enumerate().take(ki + 1).skip(1) {
        *wi = 1.0 / i as f64;
    }
    let mut term = 0.0;
    for j in 2..=ki {
        let psijm1 = psi[j - 1];
        let gamma = (hi + term) / psijm1;
        let eta = hi / psijm1;
        for i in 1..=ki + 1 - j {
            w[i] = gamma * w[i] - eta * w[i + 1];
        }
        g[j] = w[1];
        rho[j] = gamma * rho[j - 1];
        term = psijm1;
    }
    out[..dim].iter_mut().for_each(|v| *v = 0.0);
    for i in (1..=ki).rev() {
        let gi = g[i];
        let c = &phi[(i - 1) * dim..i * dim];
        for (o, ph) in out.iter_mut().zip(c) {
            *o += gi * ph;
        }
    }
    for (o, y) in out.iter_mut().zip(y_base) {
        *o = y + hi * *o;
    }
}

/// Cubic Hermite interpolant through `(t0, y0, f0)` and `(t1, y1, f1)` at `t`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hermite(
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    t1: f64,
    y1: &[f64],
    f1: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let h = t1 - t0;
    if h == 0.0 {
        out.copy_from_slice(y1);
        return;
    }
    let s = (t - t0) / h;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    for (l, o) in out.iter_mut().enumerate() {
        *o = h00 * y0[l] + h * h10 * f0[l] + h01 * y1[l] + h * h11 * f1[l];
    }
}

impl DenseOutput {
    /// Empty dense output for a system of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            pieces: Vec::new(),
            data: Vec::new(),
            pending_start: None,
        }
    }

    /// Stores the exact state `y` at the start of the next piece (a start or restart).
    pub(crate) fn mark_start(&mut self, y: &[f64]) {
        let off = self.data.len();
        self.data.extend_from_slice(&y[..self.dim]);
        self.pending_start = Some(off);
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of pieces (accepted steps kept).
    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    /// `true` when no step has been stored.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// `(start, end)` of the covered span in the direction of integration.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((self.pieces.first()?.lo, self.pieces.last()?.hi))
    }

    /// The end of every piece, in order (the accepted step ends, truncated at events).
    pub fn step_ends(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces.iter().map(|p| p.hi)
    }

    /// Order of the polynomial of every piece, in order (Adams: the step's order `k` plus
    /// one, as INTRP; Hermite: 3).
    pub fn piece_orders(&self) -> impl Iterator<Item = usize> + '_ {
        self.pieces.iter().map(|p| match p.kind {
            Kind::Adams { ki, .. } => ki,
            Kind::Hermite { .. } => 3,
        })
    }

    /// Order of the last piece's polynomial (as [`DenseOutput::piece_orders`]), 0 if none.
    pub(crate) fn last_order(&self) -> usize {
        self.pieces.last().map_or(0, |p| match p.kind {
            Kind::Adams { ki, .. } => ki,
            Kind::Hermite { .. } => 3,
        })
    }

    /// Appends an Adams piece valid on `[lo, hi]` (see [`adams_intrp`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push_adams(
        &mut self,
        lo: f64,
        hi: f64,
        t_base: f64,
        ki: usize,
        y_base: &[f64],
        psi: &[f64],
        phi: &[f64],
    ) {
        let off = self.data.len();
        self.data.extend_from_slice(&y_base[..self.dim]);
        self.data.extend_from_slice(&psi[..ki]);
        self.data.extend_from_slice(&phi[..ki * self.dim]);
        self.pieces.push(Piece {
            lo,
            hi,
            kind: Kind::Adams { t_base, ki },
            off,
            start: self.pending_start.take(),
        });
    }

    /// Appends a cubic Hermite piece on `[t0, t1]`.
    pub(crate) fn push_hermite(
        &mut self,
        t0: f64,
        y0: &[f64],
        f0: &[f64],
        t1: f64,
        y1: &[f64],
        f1: &[f64],
    ) {
        let off = self.data.len();
        for v in [y0, f0, y1, f1] {
            self.data.extend_from_slice(&v[..self.dim]);
        }
        self.pieces.push(Piece {
            lo: t0,
            hi: t1,
            kind: Kind::Hermite { t0, t1 },
            off,
            start: self.pending_start.take(),
        });
    }

    /// Drops every piece and start state (the driver's keep-only-the-last-step mode).
    pub(crate) fn clear(&mut self) {
        self.pieces.clear();
        self.data.clear();
        self.pending_start = None;
    }

    /// Drops the last piece and the start state it began with (a step the driver's
    /// observer has flown again from its start).
    pub(crate) fn pop_last(&mut self) {
        if let Some(p) = self.pieces.pop() {
            self.data.truncate(p.start.unwrap_or(p.off).min(p.off));
            self.pending_start = None;
        }
    }

    /// Ends the last piece at `t` (an event inside that step stopped or restarted the
    /// integration there).
    pub(crate) fn truncate_last(&mut self, t: f64) {
        if let Some(p) = self.pieces.last_mut() {
            p.hi = t;
        }
    }

    /// Derivative `f` at the far end of the last step's polynomial *before* any
    /// truncation (Adams: `φ_1`, which is `f(t_base, y_base)` after a step; Hermite: `f1`).
    pub(crate) fn last_end_derivative(&self) -> Option<&[f64]> {
        let p = self.pieces.last()?;
        let d = self.dim;
        Some(match p.kind {
            Kind::Adams { ki, .. } => &self.data[p.off + d + ki..p.off + 2 * d + ki],
            Kind::Hermite { .. } => &self.data[p.off + 3 * d..p.off + 4 * d],
        })
    }

    fn eval_piece(&self, p: &Piece, t: f64, out: &mut [f64]) {
        let d = self.dim;
        let x = &self.data[p.off..];
        match p.kind {
            Kind::Adams { t_base, ki } => {
                let (y, rest) = x.split_at(d);
                let (psi, phi) = rest.split_at(ki);
                adams_intrp(d, t_base, y, psi, &phi[..ki * d], ki, t, out);
            }
            Kind::Hermite { t0, t1 } => hermite(
                t0,
                &x[..d],
                &x[d..2 * d],
                t1,
                &x[2 * d..3 * d],
                &x[3 * d..4 * d],
                t,
                out,
            ),
        }
    }

    /// Evaluates the last piece at `t` (inside or, as an extrapolation, outside it).
    pub fn eval_last(&self, t: f64, out: &mut [f64]) {
        if let Some(p) = self.pieces.last() {
            self.eval_piece(p, t, out);
        }
    }

    /// Writes the state at `t` into `out` (length [`DenseOutput::dim`]) and returns
    /// `true`, or returns `false` when `t` lies outside [`DenseOutput::span`].
    ///
    /// The piece is found by bisection (`O(log n)`); see the type docs for the junctions.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> bool {
        let Some((a, b)) = self.span() else {
            return false;
        };
        let dir = if b >= a { 1.0 } else { -1.0 };
        if !(dir * (t - a) >= 0.0 && dir * (b - t) >= 0.0) {
            return false;
        }
        // First piece with hi ≥ t: the step that ends at t, at a junction.
        let i = self.pieces.partition_point(|p| dir * p.hi < dir * t);
        let i = i.min(self.pieces.len() - 1);
        // A (re)start at t: its exact state (after the jump).
        let starts_here = |p: &Piece| p.lo == t && p.start.is_some();
        let exact = if starts_here(&self.pieces[i]) {
            self.pieces[i].start
        } else {
            self.pieces
                .get(i + 1)
                .filter(|p| starts_here(p))
                .and_then(|p| p.start)
        };
        if let Some(off) = exact {
            out.copy_from_slice(&self.data[off..off + self.dim]);
        } else {
            self.eval_piece(&self.pieces[i], t, out);
        }
        true
    }
}
