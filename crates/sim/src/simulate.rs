//! One quarter-car run: build the strut, integrate with DOPRI5 piece by piece between the
//! floor's breakpoints (no step straddles one), locate events, accumulate the metrics over
//! the accepted steps ([`StepMetrics`]), sample on a uniform grid for the outputs.
//!
//! Allocation: the sample columns are reserved for the whole run at setup; the integration
//! loop itself (right-hand side, dense output, event location) allocates nothing. Event
//! records are pushed only when an event happens.

use crate::actuation::{ActuatorCommand, LoadStep};
use crate::actuators::{self, Actuators};
use crate::concept::{Concept, Form, StrutModel};
use crate::frame::{FrameKind, QuarterCar, Signals, state_len};
use crate::method::{Method, Solver};
use crate::metrics::{self, MetricContext, Metrics, StepMetrics};
use crate::road::{Road, RoadError, RoadSpec};
use sdu_model::UnitParams;
use sdu_model::strut::Strut;
use sdu_ode::{Control, Dopri5Options, OdeError, StopReason, Tolerances};
use serde::Serialize;

/// What to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Concept.
    pub concept: Concept,
    /// Model form.
    pub form: Form,
    /// Frame.
    pub frame: FrameKind,
    /// Floor.
    pub road: RoadSpec,
    /// Travel speed [m/s].
    pub speed_m_s: f64,
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Output sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Integrator tolerances.
    pub tol: Tolerances,
    /// Integration method.
    pub method: Method,
    /// Actuator script (oleo physical only), sorted by time.
    pub actuation: Vec<ActuatorCommand>,
    /// Load steps, sorted by time.
    pub load_steps: Vec<LoadStep>,
}

impl RunSpec {
    /// The thesis bump run of `concept` at 1.3 m/s for 3 s, 10 kHz samples, rtol 1e-8.
    pub fn thesis_bump(concept: Concept, form: Form, frame: FrameKind) -> Self {
        Self {
            concept,
            form,
            frame,
            road: RoadSpec::Bump(None, None),
            speed_m_s: 1.3,
            duration_s: 3.0,
            sample_rate_hz: 10_000.0,
            tol: Tolerances {
                rtol: 1e-8,
                atol: 1e-10,
            },
            method: Method::Dopri5,
            actuation: Vec::new(),
            load_steps: Vec::new(),
        }
    }
}

/// A setting of a run (not a unit parameter): what it is, its unit and allowed range,
/// declared once here and checked by [`simulate`] and by every command that takes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// Name, e.g. `speed`.
    pub name: &'static str,
    /// Unit (SI).
    pub unit: &'static str,
    /// Allowed values.
    pub range: sdu_params::Range,
    /// Why these bounds.
    pub source: &'static str,
}

impl Setting {
    /// `Ok` when `v` is allowed, else the error naming this setting.
    pub fn check(&'static self, v: f64) -> Result<(), SimError> {
        if self.range.contains(v) {
            Ok(())
        } else {
            Err(SimError::Setting {
                setting: self,
                value: v,
            })
        }
    }
}

/// Travel speed over the floor.
pub static SPEED: Setting = Setting {
    name: "speed",
    unit: "m/s",
    range: sdu_params::Range {
        min: 0.0,
        min_exclusive: true,
        max: 20.0,
        max_exclusive: false,
    },
    source: "assumed: 20 m/s is far past any AGV (the thesis unit: 1.3 m/s)",
};

/// Simulated time.
pub static DURATION: Setting = Setting {
    name: "duration",
    unit: "s",
    range: sdu_params::Range {
        min: 0.0,
        min_exclusive: true,
        max: 3600.0,
        max_exclusive: false,
    },
    source: "assumed: an hour of floor at 10 kHz is past any single-run study",
};

/// Output sample rate.
pub static SAMPLE_RATE: Setting = Setting {
    name: "sample rate",
    unit: "Hz",
    range: sdu_params::Range::closed(10.0, 1e6),
    source: "assumed: 10 Hz resolves the body mode; 1 MHz is beyond the contact mode",
};

/// Relative integration tolerance.
pub static RTOL: Setting = Setting {
    name: "relative tolerance",
    unit: "-",
    range: sdu_params::Range::closed(1e-13, 1e-2),
    source: "1e-13: a few ulps of f64 above which DOPRI5 still converges; 1e-2: coarser \
             gives no usable peaks (assumed)",
};

/// Check the settings of a run against their declarations.
pub fn check_settings(
    speed_m_s: f64,
    duration_s: f64,
    sample_rate_hz: f64,
    rtol: f64,
) -> Result<(), SimError> {
    SPEED.check(speed_m_s)?;
    DURATION.check(duration_s)?;
    SAMPLE_RATE.check(sample_rate_hz)?;
    RTOL.check(rtol)?;
    let n_samples = (duration_s * sample_rate_hz).floor() as usize + 1;
    let bytes = series_bytes(n_samples);
    if bytes > SERIES_BUDGET_BYTES {
        return Err(SimError::Memory {
            bytes,
            samples: n_samples,
            max_sample_rate_hz: ((SERIES_BUDGET_BYTES / (8 * MAX_COLUMNS)) as f64 - 1.0)
                / duration_s,
        });
    }
    Ok(())
}

/// A run that could not be done.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// Bad floor.
    #[error(transparent)]
    Road(#[from] RoadError),
    /// The strut cannot be built from these parameters.
    #[error("cannot build the {concept} strut")]
    Model {
        /// Concept name.
        concept: &'static str,
        /// Why.
        source: sdu_model::ModelError,
    },
    /// Invalid run settings.
    #[error("{0}")]
    Spec(String),
    /// Actuator commands for a strut without valves or plunger (all but the oleo strut in
    /// the physical form).
    #[error(
        "the {concept} strut ({form} form) has no valves or plunger to actuate; only the oleo strut in the physical form has them"
    )]
    NotActuated {
        /// Concept name.
        concept: &'static str,
        /// Form name.
        form: &'static str,
    },
    /// The integrator failed.
    #[error("integration failed at t = {t:.6} s")]
    Ode {
        /// Time reached.
        t: f64,
        /// Why.
        source: OdeError,
    },
    /// A run setting outside its declared range.
    #[error(
        "{} {} [{}]: allowed {} [{}]",
        setting.name,
        sdu_params::Num(*value),
        setting.unit,
        setting.range,
        setting.unit
    )]
    Setting {
        /// Which.
        setting: &'static Setting,
        /// The value given.
        value: f64,
    },
    /// The time series would not fit the memory budget ([`SERIES_BUDGET_BYTES`]).
    #[error(
        "the time series would take {:.2} GB ({samples} samples of up to {MAX_COLUMNS} columns), over the budget of {:.2} GB; lower the sample rate (at most {:.0} Hz for this duration) or the duration",
        *bytes as f64 / 1e9,
        SERIES_BUDGET_BYTES as f64 / 1e9,
        max_sample_rate_hz.floor()
    )]
    Memory {
        /// Estimated size of the series \[bytes\].
        bytes: u64,
        /// Samples it would hold.
        samples: usize,
        /// The highest sample rate that fits for the run's duration \[Hz\].
        max_sample_rate_hz: f64,
    },
    /// The actuator or load script cannot apply to this run.
    #[error(transparent)]
    Schedule(#[from] crate::actuation::ScheduleError),
    /// Events keep firing (chattering contact).
    #[error(
        "more than {0} events located; the contact is chattering — check the roller parameters"
    )]
    TooManyEvents(usize),
}

/// A located event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventRecord {
    /// Time \[s\].
    pub t_s: f64,
    /// What happened, e.g. `contact_lost`, `wheel_landed`, `strut_bump_stop`.
    pub name: String,
}

/// Uniformly sampled columns; names carry units.
#[derive(Clone, Debug, Default)]
pub struct TimeSeries {
    /// Column names (with units), e.g. `body_z_m`.
    pub names: Vec<String>,
    /// Columns, each `len()` samples.
    pub columns: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Integrator statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
}

/// The result of [`simulate`].
#[derive(Clone, Debug)]
pub struct RunResult {
    /// What was run.
    pub spec: RunSpec,
    /// Human label of the floor.
    pub road_label: String,
    /// Samples.
    pub series: TimeSeries,
    /// Metrics.
    pub metrics: Metrics,
    /// Located events.
    pub events: Vec<EventRecord>,
    /// Integrator statistics.
    pub stats: SolverStats,
}

/// Fixed column layout.
pub const BASE_COLUMNS: [&str; 18] = [
    "time_s",
    "floor_z_m",
    "wheel_z_m",
    "body_z_m",
    "difference_z_m",
    "wheel_v_m_s",
    "body_v_m_s",
    "difference_v_m_s",
    "wheel_a_m_s2",
    "body_a_m_s2",
    "difference_a_m_s2",
    "stroke_m",
    "strut_force_n",
    "contact_force_n",
    "pressure_gauge_pa",
    "gas_pressure_gauge_pa",
    "cavitating",
    "end_stop",
];

const MAX_EVENTS: usize = 100_000;

/// The most memory one run's time series may take \[bytes\]: 1 GiB. Assumed: an engineering
/// laptop of 8 GB runs a sweep of a few such runs at once; a longer record than fits is a
/// recording job (`sdu sil --record`), not a time series held in memory.
pub const SERIES_BUDGET_BYTES: u64 = 1 << 30;

/// The most columns a run's series has: the base columns, three strut-specific ones and the
/// actuator columns.
pub const MAX_COLUMNS: u64 = (BASE_COLUMNS.len() + 3 + crate::actuators::COLUMNS.len()) as u64;

/// Upper bound of the memory a series of `n_samples` takes \[bytes\], before it is allocated.
pub fn series_bytes(n_samples: usize) -> u64 {
    (n_samples as u64).saturating_mul(8 * MAX_COLUMNS)
}

/// Simulate one run.
pub fn simulate(p: &UnitParams, spec: &RunSpec) -> Result<RunResult, SimError> {
    let (road, strut, n_samples) = prepare(p, spec)?;
    let mut cols = Columns(Vec::new());
    // Columns, reserved up front (the widest layout; the unused ones are dropped below).
    cols.0 = (0..ROW_LEN)
        .map(|_| Vec::with_capacity(n_samples))
        .collect();
    let core = with_state_len!(
        state_len(spec.frame, &strut),
        run_n(p, spec, &road, strut, n_samples, &mut cols, Vec::new())
    )?;
    let mut columns = cols.0;
    columns.truncate(core.names.len());
    let series = TimeSeries {
        names: core.names,
        columns,
    };
    let mut metrics = metrics::compute(&core.acc, &core.ctx);
    if core.actuated {
        actuated_metrics(
            &mut metrics,
            p,
            |n| series.column(n).and_then(|c| c.first().copied()),
            |n| series.column(n).and_then(|c| c.last().copied()),
            series
                .column("stepper_alarm")
                .map(|c| c.iter().any(|&a| a > 0.5)),
        );
    }
    Ok(RunResult {
        spec: spec.clone(),
        road_label: spec.road.label(p),
        series,
        metrics,
        events: core.events,
        stats: core.stats,
    })
}

/// Call `$f::<N>(args…)` with the const `N` equal to the runtime state length.
macro_rules! with_state_len {
    ($n:expr, $f:ident($($a:expr),*)) => {
        match $n {
            2 => $f::<2>($($a),*),
            3 => $f::<3>($($a),*),
            4 => $f::<4>($($a),*),
            5 => $f::<5>($($a),*),
            6 => $f::<6>($($a),*),
            7 => $f::<7>($($a),*),
            8 => $f::<8>($($a),*),
            other => Err(SimError::Spec(format!("internal: unsupported state length {other}"))),
        }
    };
}
pub(crate) use with_state_len;

/// Where the uniform samples of a run go: stored as columns ([`simulate`]) or streamed
/// into the sample-based metrics ([`simulate_metrics`]).
trait Recorder {
    /// One sample row: the base columns, the strut's aux columns, the actuator columns (as
    /// many as the run records).
    fn push(&mut self, row: &[f64]);
    /// Whether this recorder takes the samples at all (a run that needs only its metrics,
    /// which come from the integration, takes none).
    fn wants_samples(&self) -> bool {
        true
    }
}

/// Stored columns.
struct Columns(Vec<Vec<f64>>);

impl Recorder for Columns {
    #[inline]
    fn push(&mut self, row: &[f64]) {
        for (c, v) in self.0.iter_mut().zip(row) {
            c.push(*v);
        }
    }
}

/// The row of the largest layout (base, three aux, actuators).
const ROW_LEN: usize = MAX_COLUMNS as usize;

/// Streamed samples, where the actuated metrics need them: the first and the last row and
/// whether a column was ever set (the stepper alarm). Every other metric comes from the
/// integration: without the actuated plant no sample is taken.
struct Streamed {
    first: Option<[f64; ROW_LEN]>,
    last: [f64; ROW_LEN],
    ever_set: [bool; ROW_LEN],
    n: usize,
    /// The actuated metrics read the rows.
    rows: bool,
}

impl Recorder for Streamed {
    fn wants_samples(&self) -> bool {
        self.rows
    }
    #[inline]
    fn push(&mut self, row: &[f64]) {
        self.n += 1;
        let k = row.len().min(ROW_LEN);
        self.last[..k].copy_from_slice(&row[..k]);
        for (e, v) in self.ever_set.iter_mut().zip(&row[..k]) {
            *e |= *v > 0.5;
        }
        if self.first.is_none() {
            self.first = Some(self.last);
        }
    }
}

/// What one integration leaves besides its samples.
struct Core {
    names: Vec<String>,
    acc: StepMetrics,
    ctx: MetricContext,
    events: Vec<EventRecord>,
    stats: SolverStats,
    actuated: bool,
}

/// A run whose samples were streamed: its metrics and statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricsRun {
    /// Metrics, equal to [`simulate`]'s for the same run.
    pub metrics: Metrics,
    /// Located events.
    pub events: usize,
    /// Integrator statistics.
    pub stats: SolverStats,
}

/// Scratch memory of [`simulate_metrics`], kept between runs so that a sweep's runs do not
/// allocate once it has grown to the longest run: the steps the settling keeps.
#[derive(Clone, Debug, Default)]
pub struct MetricsScratch {
    settle: Vec<metrics::SettleStep>,
}

/// The metrics of one run, no samples stored: what a sweep needs. The metrics equal
/// [`simulate`]'s (the same integration); no sample is taken unless the actuated plant's
/// metrics need its rows; the settling's kept steps are in `scratch`, reused.
pub fn simulate_metrics(
    p: &UnitParams,
    spec: &RunSpec,
    scratch: &mut MetricsScratch,
) -> Result<MetricsRun, SimError> {
    let (road, strut, n_samples) = prepare(p, spec)?;
    let mut rec = Streamed {
        first: None,
        last: [f64::NAN; ROW_LEN],
        ever_set: [false; ROW_LEN],
        n: 0,
        rows: strut.actuated().is_some(),
    };
    let buffer = core::mem::take(&mut scratch.settle);
    let core = with_state_len!(
        state_len(spec.frame, &strut),
        run_n(p, spec, &road, strut, n_samples, &mut rec, buffer)
    )?;
    let mut metrics = metrics::compute(&core.acc, &core.ctx);
    if core.actuated {
        let at = |n: &str| core.names.iter().position(|x| x == n);
        let first = rec.first;
        actuated_metrics(
            &mut metrics,
            p,
            |n| at(n).and_then(|i| first.map(|r| r[i])),
            |n| at(n).map(|i| rec.last[i]).filter(|_| rec.n > 0),
            at("stepper_alarm").map(|i| rec.ever_set[i]),
        );
    }
    let run = MetricsRun {
        metrics,
        events: core.events.len(),
        stats: core.stats,
    };
    scratch.settle = core.acc.into_buffer();
    Ok(run)
}

/// The floor, the strut and the number of samples of `spec`, checked.
fn prepare(p: &UnitParams, spec: &RunSpec) -> Result<(Road, StrutModel, usize), SimError> {
    check_settings(
        spec.speed_m_s,
        spec.duration_s,
        spec.sample_rate_hz,
        spec.tol.rtol,
    )?;
    let n_samples = (spec.duration_s * spec.sample_rate_hz).floor() as usize + 1;
    let mass = sdu_params::lookup(sdu_params::Params::fields(p), "unit.sprung_mass_kg")
        .ok_or_else(|| SimError::Spec("internal: unit.sprung_mass_kg is not declared".into()))?
        .2;
    crate::actuation::check_schedule(
        &spec.actuation,
        &spec.load_steps,
        p.sprung_mass_kg,
        mass,
        spec.duration_s,
    )?;
    let road = spec.road.build(p, spec.speed_m_s)?;
    let strut =
        StrutModel::build(spec.concept, spec.form, p).map_err(|source| SimError::Model {
            concept: spec.concept.name(),
            source,
        })?;
    Ok((road, strut, n_samples))
}

/// The metrics of the actuated plant from the first and last sample of its columns.
fn actuated_metrics(
    m: &mut Metrics,
    p: &UnitParams,
    first: impl Fn(&str) -> Option<f64>,
    last: impl Fn(&str) -> Option<f64>,
    stepper_alarm: Option<bool>,
) {
    m.final_absolute_stroke_m = last("absolute_stroke_m");
    m.gas_mass_initial_kg = first("gas_mass_kg");
    m.gas_mass_final_kg = last("gas_mass_kg");
    m.reservoir_pressure_final_bar = last("reservoir_pressure_gauge_pa").map(|p| p / 1e5);
    m.stepper_alarm = stepper_alarm;
    m.gas_pressure_above_valve_rating = m
        .max_gas_pressure_bar
        .map(|p_bar| p_bar * 1e5 > p.pneumatics.valve_max_pressure_gauge_pa);
}

fn run_n<const N: usize>(
    p: &UnitParams,
    spec: &RunSpec,
    road: &Road,
    strut: StrutModel,
    n_samples: usize,
    rec: &mut dyn Recorder,
    settle_buffer: Vec<metrics::SettleStep>,
) -> Result<Core, SimError> {
    let aux_names = strut.aux_names();
    let mut sys = QuarterCar::<N>::new(p, strut, spec.frame, road, spec.speed_m_s)
        .ok_or_else(|| SimError::Spec("internal: state length mismatch".into()))?;
    let event_names = sys.event_names();
    if !spec.actuation.is_empty() && sys.strut.actuated().is_none() {
        return Err(SimError::NotActuated {
            concept: spec.concept.name(),
            form: spec.form.name(),
        });
    }
    let initial_area = sys.strut.actuated().map_or(1.0, |a| a.area_fraction);
    let mut act = Actuators::new(
        p,
        &spec.actuation,
        &spec.load_steps,
        sys.strut.actuated().is_some(),
        initial_area,
    );

    let mut names: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    names.extend(
        aux_names
            .iter()
            .filter(|n| !n.is_empty())
            .map(|n| n.to_string()),
    );
    let n_aux = names.len() - BASE_COLUMNS.len();
    // Actuator columns only where there is something to record.
    let with_act = act.actuated() || !spec.load_steps.is_empty();
    if with_act {
        names.extend(actuators::COLUMNS.iter().map(|s| s.to_string()));
    }
    let width = names.len();
    let sampling = rec.wants_samples();
    let dt = 1.0 / spec.sample_rate_hz;
    let mut next_k: usize = 1;

    // The floor's breakpoints (copied: `sys` is lent to the solver), once per run.
    let mut bp_store = [0.0; 4];
    let nb = sys.breakpoints_s().len();
    bp_store[..nb].copy_from_slice(sys.breakpoints_s());
    let breakpoints = &bp_store[..nb];
    let base_opts = Dopri5Options {
        tol: spec.tol,
        ..Dopri5Options::default()
    };
    let mut solver = Solver::<N>::new(spec.method, base_opts);
    let mut t = 0.0;
    let mut y = sys.initial_state();
    act.advance(0.0, &mut sys, &y);
    let start_branch = sys.start_branch_t_s();
    if sampling {
        rec.push(&sample_row(&sys, act.row(&sys, &y), 0.0, &y, start_branch, n_aux)[..width]);
    }
    let mut events = Vec::new();
    let mut stats = SolverStats::default();
    let mut contact_loss_event = false;
    let mut acc = StepMetrics::new(road.final_height_m(), settle_buffer);
    while t < spec.duration_s {
        // The next discrete instant of the actuators, or the end; the floor's breakpoints
        // are the stops of the piecewise integration inside.
        let next_act = act.next_time(t);
        let stop = spec.duration_s.min(if next_act > t {
            next_act
        } else {
            f64::INFINITY
        });
        // The discrete state is constant until `stop`: evaluate with this snapshot.
        let snapshot = sys.clone();
        let discrete = act.discrete(&sys);
        // The signals at the end of the last step, valid as the start of the next one while
        // it continues on the same branch of the floor.
        let mut carry: Option<(f64, Signals)> = None;
        while t < stop {
            let sol = solver
                .solve_piecewise(&mut sys, t, &y, stop, breakpoints, |d| {
                    let (t0, t1) = (d.t_start(), d.t_end());
                    // Steps never straddle a breakpoint: the middle fixes the floor branch.
                    let branch = 0.5 * (t0 + t1);
                    let mut scratch = [0.0; N];
                    let mut yk = [0.0; N];
                    let s0 = match carry {
                        Some((tc, s)) if tc == t0 && !breakpoints.contains(&t0) => s,
                        _ => {
                            d.eval(t0, &mut yk);
                            snapshot.evaluate_on(t0, &yk, &mut scratch, branch)
                        }
                    };
                    d.eval(branch, &mut yk);
                    let sm = snapshot.evaluate_on(branch, &yk, &mut scratch, branch);
                    let s1 = snapshot.evaluate_on(t1, d.y_end(), &mut scratch, branch);
                    acc.step(t0, [&s0, &sm, &s1], t1 - t0, |theta| {
                        let tr = t0 + theta * (t1 - t0);
                        d.eval(tr, &mut yk);
                        snapshot.evaluate_on(tr, &yk, &mut scratch, branch)
                    });
                    carry = Some((t1, s1));
                    while sampling && next_k < n_samples {
                        let tk = next_k as f64 * dt;
                        if tk > t1 {
                            break;
                        }
                        d.eval(tk.max(t0), &mut yk);
                        let row = Actuators::row_from(discrete, &snapshot, &yk);
                        rec.push(&sample_row(&snapshot, row, tk, &yk, branch, n_aux)[..width]);
                        next_k += 1;
                    }
                    Control::Continue
                })
                .map_err(|source| SimError::Ode { t, source })?;
            let st = solver.stats();
            stats.rhs_evals += st.rhs_evals;
            stats.accepted_steps += st.accepted;
            stats.rejected_steps += st.rejected;
            t = sol.t;
            y = sol.y;
            match sol.reason {
                StopReason::ReachedEnd | StopReason::ObserverStop => break,
                StopReason::Event { index, rising } => {
                    let base = event_names.get(index).copied().unwrap_or("event");
                    let name = match (base, rising) {
                        ("contact_force", false) => {
                            contact_loss_event = true;
                            "contact_lost".to_string()
                        }
                        ("contact_force", true) => "contact_force_rising".to_string(),
                        ("contact_penetration", true) => "wheel_landed".to_string(),
                        ("contact_penetration", false) => "wheel_left_floor".to_string(),
                        (n, true) => format!("{n}_released"),
                        (n, false) => format!("{n}_contact"),
                    };
                    events.push(EventRecord { t_s: t, name });
                    if events.len() > MAX_EVENTS {
                        return Err(SimError::TooManyEvents(MAX_EVENTS));
                    }
                }
            }
        }
        act.advance(t, &mut sys, &y);
    }
    // The last grid point may sit a rounding error past the end.
    while sampling && next_k < n_samples {
        rec.push(&sample_row(&sys, act.row(&sys, &y), next_k as f64 * dt, &y, t, n_aux)[..width]);
        next_k += 1;
    }
    let ctx = MetricContext {
        settle_reference_m: road.final_height_m(),
        feature_start_s: road.start_time_s(spec.speed_m_s),
        two_dof: spec.frame == FrameKind::TwoDof,
        static_contact_n: sys.static_contact_n(),
        static_pressure_gauge_pa: if spec.concept.has_pressure() {
            sys.strut.static_pressure_gauge_pa()
        } else {
            None
        },
        contact_loss_event,
        servo: spec.concept == Concept::Servo,
    };
    Ok(Core {
        names,
        acc,
        ctx,
        events,
        stats,
        actuated: act.actuated(),
    })
}

/// One sample row (model signals, with the floor on the branch that holds at `branch_t_s`,
/// then the aux and the actuator columns), in the largest layout; a run records its first
/// `names.len()` values.
fn sample_row<const N: usize>(
    model: &QuarterCar<'_, N>,
    act_row: [f64; 7],
    t: f64,
    y: &[f64; N],
    branch_t_s: f64,
    n_aux: usize,
) -> [f64; ROW_LEN] {
    let mut scratch = [0.0; N];
    let s = model.evaluate_on(t, y, &mut scratch, branch_t_s);
    let mut row = [0.0; ROW_LEN];
    let base = [
        t,
        s.floor.z_m,
        s.wheel[0],
        s.body[0],
        s.body[0] - s.wheel[0],
        s.wheel[1],
        s.body[1],
        s.body[1] - s.wheel[1],
        s.wheel[2],
        s.body[2],
        s.body[2] - s.wheel[2],
        s.stroke[0],
        s.strut_force_n,
        s.contact_force_n,
        s.pressure_gauge_pa,
        s.gas_pressure_gauge_pa,
        f64::from(u8::from(s.cavitating)),
        f64::from(u8::from(s.end_stop)),
    ];
    let nb = BASE_COLUMNS.len();
    row[..nb].copy_from_slice(&base);
    row[nb..nb + n_aux].copy_from_slice(&s.aux[..n_aux]);
    let k = (ROW_LEN - nb - n_aux).min(act_row.len());
    row[nb + n_aux..nb + n_aux + k].copy_from_slice(&act_row[..k]);
    row
}

/// Only the integration (no sampling, no metrics): for benchmarks and speed comparisons.
/// Returns the final body displacement and velocity `[z_m, v_m_s]` and the statistics.
pub fn integrate_only(
    p: &UnitParams,
    spec: &RunSpec,
    road: &Road,
) -> Result<([f64; 2], SolverStats), SimError> {
    let strut =
        StrutModel::build(spec.concept, spec.form, p).map_err(|source| SimError::Model {
            concept: spec.concept.name(),
            source,
        })?;
    with_state_len!(
        state_len(spec.frame, &strut),
        integrate_only_n(p, spec, road, strut)
    )
}

fn integrate_only_n<const N: usize>(
    p: &UnitParams,
    spec: &RunSpec,
    road: &Road,
    strut: StrutModel,
) -> Result<([f64; 2], SolverStats), SimError> {
    let mut sys = QuarterCar::<N>::new(p, strut, spec.frame, road, spec.speed_m_s)
        .ok_or_else(|| SimError::Spec("internal: state length mismatch".into()))?;
    let mut bp_store = [0.0; 4];
    let nb = sys.breakpoints_s().len();
    bp_store[..nb].copy_from_slice(sys.breakpoints_s());
    let base = Dopri5Options {
        tol: spec.tol,
        ..Dopri5Options::default()
    };
    let mut solver = Solver::<N>::new(spec.method, base);
    solver.set_dense_output(false); // nothing is sampled here
    let (mut t, mut y) = (0.0, sys.initial_state());
    let mut stats = SolverStats::default();
    while t < spec.duration_s {
        let sol = solver
            .solve_piecewise(&mut sys, t, &y, spec.duration_s, &bp_store[..nb], |_| {
                Control::Continue
            })
            .map_err(|source| SimError::Ode { t, source })?;
        let st = solver.stats();
        stats.rhs_evals += st.rhs_evals;
        stats.accepted_steps += st.accepted;
        stats.rejected_steps += st.rejected;
        t = sol.t;
        y = sol.y;
        if matches!(
            sol.reason,
            StopReason::ReachedEnd | StopReason::ObserverStop
        ) {
            break;
        }
    }
    Ok(([y[0], y[1]], stats))
}
