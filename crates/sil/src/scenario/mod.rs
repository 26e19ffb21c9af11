//! The named scenarios (SPEC §5, the thesis objectives of §2.4): each runs the controller
//! against the twin, measures figures and checks them against stated bounds.
//!
//! Honest outcomes: a bound states a requirement (from the thesis, a standard, a component
//! rating or — said so — an assumption) and is never chosen to make the thesis design
//! pass; where the design fails, the criterion fails and its note says why.
//!
//! Every scenario has a reduced form (short distances and durations, for CI) and a full
//! form ([`Mode::Full`]); both check the same criteria.

mod accelerate;
mod bump;
mod common;
mod factory_floor;

/// When a scenario presses Start \[s\].
pub(crate) use common::T_START_S;
mod faults;
mod iso_floor;
mod lateral_drift;
mod load_change;
mod twist;

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use crate::SilError;
use crate::record::Trace;
use crate::setup::SilSetup;

pub use common::Ratings;

/// The scenarios.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ScenarioName {
    /// Bump under one wheel at 1.3 m/s: comfort, pressures, contact.
    Bump,
    /// ±10 mm under one wheel, standing and moving: all wheels keep contact (objective 3).
    Twist,
    /// 600 → 1000 kg: levelling restores the ride height.
    LoadChange,
    /// 0 → 1.3 m/s in 2 s, forward / lateral / diagonal: torques against the ratings.
    Accelerate,
    /// 10 m sideways over an uneven floor, suspended and rigid (VWSA, §2.3).
    LateralDrift,
    /// ISO 8608 class B at 1.3 m/s: ISO 2631-1 comfort and road holding per damping law.
    IsoFloor,
    /// A DIN 18202 factory floor with joints, cracks and a door threshold at 1.3 m/s:
    /// comfort and wheel load.
    FactoryFloor,
    /// Pot wire break, motor-controller fault, lost commands.
    Faults,
}

impl ScenarioName {
    /// All, in report order.
    pub const ALL: [ScenarioName; 8] = [
        ScenarioName::Bump,
        ScenarioName::Twist,
        ScenarioName::LoadChange,
        ScenarioName::Accelerate,
        ScenarioName::LateralDrift,
        ScenarioName::IsoFloor,
        ScenarioName::FactoryFloor,
        ScenarioName::Faults,
    ];

    /// The CLI name.
    pub const fn name(self) -> &'static str {
        match self {
            ScenarioName::Bump => "bump",
            ScenarioName::Twist => "twist",
            ScenarioName::LoadChange => "load-change",
            ScenarioName::Accelerate => "accelerate",
            ScenarioName::LateralDrift => "lateral-drift",
            ScenarioName::IsoFloor => "iso-floor",
            ScenarioName::FactoryFloor => "factory-floor",
            ScenarioName::Faults => "faults",
        }
    }

    /// From the CLI name.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|n| n.name() == s)
    }

    /// The run [`world`] gives the HIL server, where the scenario has several (empty: its
    /// one run).
    pub const fn world_run(self) -> &'static str {
        match self {
            ScenarioName::Twist => "moving",
            ScenarioName::Accelerate => "forward",
            ScenarioName::IsoFloor | ScenarioName::FactoryFloor => "the configured law",
            ScenarioName::Faults => "the pot wire break",
            ScenarioName::Bump | ScenarioName::LoadChange | ScenarioName::LateralDrift => "",
        }
    }

    /// What it checks, in one sentence.
    pub const fn summary(self) -> &'static str {
        match self {
            ScenarioName::Bump => {
                "the thesis bump under the left wheels at 1.3 m/s: contact, gas pressure, strut travel, accelerometer range, body acceleration against the rigid vehicle"
            }
            ScenarioName::Twist => {
                "±10 mm under one wheel, standing and driving: every wheel keeps contact (objective 3); the rigid vehicle beside it"
            }
            ScenarioName::LoadChange => {
                "a 400 kg payload on a 600 kg vehicle: levelling restores the ride height"
            }
            ScenarioName::Accelerate => {
                "0 → 1.3 m/s in 2 s at 1000 kg forward, lateral and diagonal: speed reached, torques and currents against the ratings, slip"
            }
            ScenarioName::LateralDrift => {
                "sideways over an uneven floor: heading and cross-track error, suspended against rigid (the VWSA problem)"
            }
            ScenarioName::IsoFloor => {
                "ISO 8608 class B at 1.3 m/s: ISO 2631-1 Wk comfort, road holding, stepper stalls and plunger lag for each damping law (a road standard: its band ends at 2.83 cycles/m, so nothing above 3.7 Hz is excited — not wheel hop, not the roller modes)"
            }
            ScenarioName::FactoryFloor => {
                "a DIN 18202 table 3 row 3 floor at 1.3 m/s (two tracks; wavelengths 0.05–51.2 m, 0.025–26 Hz: wheel hop is excited) with sawn joints every 6 m, a crack field and a door threshold (edges of 1–25 mm, broadband): ISO 2631-1 Wk comfort, least contact force and dynamic load ratio, the rigid vehicle beside it"
            }
            ScenarioName::Faults => {
                "pot wire break, motor-controller fault and lost commands while driving: detection, reaction, stopping distance"
            }
        }
    }
}

/// A scenario's world without its controller: the floor, the vehicle's mass at the start,
/// the script (the plant's events and the navigation's and the operator's actions) and how
/// long it lasts. The SIL runs it with the controller in process; the HIL server plays the
/// plant's part and [`World::command_script`] gives `sdu run` the rest.
#[derive(Clone, Debug)]
pub struct World {
    /// What it is.
    pub name: &'static str,
    /// The floor.
    pub floor: sdu_sim::vehicle::Floor,
    /// Vehicle mass at the start \[kg\].
    pub mass_kg: f64,
    /// The script.
    pub script: Vec<crate::script::Scheduled>,
    /// Duration \[s\].
    pub duration_s: f64,
    /// The integrator's step cap for the floor's features \[s\].
    pub step_cap_s: f64,
}

impl World {
    /// The script's navigation and operator actions in the runtime's command-script
    /// grammar (`sdu run --commands`; docs/io.md): commands, buttons, the e-stop chain,
    /// the command link. The plant's events are not in it.
    pub fn command_script(&self) -> String {
        use crate::script::Action;
        let mut lines = Vec::new();
        for s in &self.script {
            let t = format!("{}s", sdu_params::Num(s.t_s));
            let what = match s.action {
                Action::Command(c) => format!(
                    "vx={}, vy={}, wz={}",
                    sdu_params::Num(c.vx_m_s),
                    sdu_params::Num(c.vy_m_s),
                    sdu_params::Num(c.wz_rad_s)
                ),
                Action::Start => "start".into(),
                Action::Stop => "stop".into(),
                Action::Reset => "reset".into(),
                Action::EStop(open) => format!("estop={}", if open { "on" } else { "off" }),
                Action::CommandsLost(lost) => {
                    format!("commands={}", if lost { "off" } else { "on" })
                }
                _ => continue,
            };
            lines.push(format!("{t}:{what}"));
        }
        lines.join("\n") + "\n"
    }
}

/// A scenario's world for the HIL server: its main run (load-change: the load; twist:
/// driving over the plate and the pit; bump: the suspended vehicle; accelerate: forward;
/// iso-floor and factory-floor: the configured damping law; faults: the pot wire break; lateral-drift: the
/// suspended vehicle).
pub fn world(name: ScenarioName, setup: &SilSetup, mode: Mode) -> Result<World, SilError> {
    match name {
        ScenarioName::LateralDrift => lateral_drift::world(setup, mode),
        ScenarioName::LoadChange => Ok(load_change::world(setup, mode)),
        ScenarioName::Twist => twist::world(setup, mode),
        ScenarioName::Bump => bump::world(setup),
        ScenarioName::Accelerate => Ok(accelerate::world(setup, mode)),
        ScenarioName::IsoFloor => iso_floor::world(setup, mode),
        ScenarioName::FactoryFloor => factory_floor::world(setup, mode),
        ScenarioName::Faults => Ok(faults::world(setup, mode)),
    }
}

/// Reduced (CI) or full length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Short distances and durations.
    Reduced,
    /// The full scenario.
    Full,
}

impl Mode {
    /// `reduced` or `full`, as the outcomes spell it.
    pub const fn name(self) -> &'static str {
        match self {
            Mode::Reduced => "reduced",
            Mode::Full => "full",
        }
    }
}

/// How a value is compared with its bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Relation {
    /// value ≤ bound.
    #[serde(rename = "<=")]
    AtMost,
    /// value ≥ bound.
    #[serde(rename = ">=")]
    AtLeast,
    /// value > bound.
    #[serde(rename = ">")]
    Above,
}

impl Relation {
    /// The symbol.
    pub const fn symbol(self) -> &'static str {
        match self {
            Relation::AtMost => "≤",
            Relation::AtLeast => "≥",
            Relation::Above => ">",
        }
    }
}

pub use sdu_design::SourceKind;

/// How many of `criteria` fail, per kind of source ([`SourceKind::ALL`]'s order; kinds with
/// none left out).
pub fn failed_by_kind<'a>(
    criteria: impl IntoIterator<Item = &'a Criterion> + Clone,
) -> Vec<(SourceKind, usize)> {
    SourceKind::ALL
        .iter()
        .map(|&k| {
            let n = criteria
                .clone()
                .into_iter()
                .filter(|c| !c.pass && c.source_kind == k)
                .count();
            (k, n)
        })
        .filter(|(_, n)| *n > 0)
        .collect()
}

/// Failures by kind as a phrase: `failing: 1 thesis objective, 2 assumed` (empty: none).
pub fn failures_text(failed: &[(SourceKind, usize)]) -> String {
    if failed.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = failed
        .iter()
        .map(|(k, n)| format!("{n} {}", k.label()))
        .collect();
    format!("failing: {}", parts.join(", "))
}

/// One pass/fail check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Criterion {
    /// What is checked.
    pub name: String,
    /// The bound.
    pub bound: f64,
    /// How the value must compare with the bound.
    pub relation: Relation,
    /// The measured value.
    pub value: f64,
    /// Unit of value and bound.
    pub unit: String,
    /// Whether it holds (a non-finite value fails).
    pub pass: bool,
    /// Where the bound comes from.
    pub source: String,
    /// Who set the bound.
    pub source_kind: SourceKind,
    /// Why it fails (empty when it passes).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub why: String,
    /// The thesis objective (§2.4, numbered 1–7) this criterion measures, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<u8>,
}

impl Criterion {
    /// Check `value` against `bound`.
    pub fn new(
        name: impl Into<String>,
        relation: Relation,
        bound: f64,
        value: f64,
        unit: &str,
        source_kind: SourceKind,
        source: &str,
    ) -> Self {
        let pass = value.is_finite()
            && match relation {
                Relation::AtMost => value <= bound,
                Relation::AtLeast => value >= bound,
                Relation::Above => value > bound,
            };
        Self {
            name: name.into(),
            bound,
            relation,
            value,
            unit: unit.to_string(),
            pass,
            source: source.to_string(),
            source_kind,
            why: String::new(),
            objective: None,
        }
    }

    /// Mark it as evidence for thesis objective `n` (§2.4).
    pub fn objective(mut self, n: u8) -> Self {
        self.objective = Some(n);
        self
    }

    /// The explanation shown when it fails.
    pub fn because(mut self, why: impl Into<String>) -> Self {
        if !self.pass {
            self.why = why.into();
        }
        self
    }

    /// `≤ 22` — the relation and the bound, as the outcome tables print them.
    pub fn bound_text(&self) -> String {
        format!("{} {}", self.relation.symbol(), num(self.bound))
    }
}

/// A measured figure as the outcome tables and the report print it: about four
/// significant digits, integers as integers, `1.500e-5` outside `[1e-3, 1e6)`.
pub fn num(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    let a = v.abs();
    if v.fract() == 0.0 && a < 1e7 {
        return format!("{v:.0}");
    }
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// One recorded run of a scenario (a scenario may have several: suspended and rigid, one
/// per direction or law).
#[derive(Clone, Debug)]
pub struct RecordedRun {
    /// Short name (`oleo`, `rigid`, `forward`, `skyhook`, …).
    pub name: String,
    /// The trace.
    pub trace: Trace,
}

/// The result of one scenario.
#[derive(Clone, Debug, Serialize)]
pub struct ScenarioOutcome {
    /// The scenario's name.
    pub scenario: String,
    /// Reduced or full.
    pub mode: &'static str,
    /// All criteria hold.
    pub pass: bool,
    /// The checks.
    pub criteria: Vec<Criterion>,
    /// Measured figures, unit-suffixed keys.
    pub metrics: BTreeMap<String, f64>,
    /// Findings in words.
    pub notes: Vec<String>,
    /// Simulated time over all runs \[s\].
    pub simulated_s: f64,
    /// Wall-clock time \[s\] (not deterministic).
    pub wall_s: f64,
    /// Simulated over wall time.
    pub real_time_factor: f64,
    /// The recorded runs.
    #[serde(skip)]
    pub runs: Vec<RecordedRun>,
}

impl ScenarioOutcome {
    fn new(name: ScenarioName, mode: Mode) -> Self {
        Self {
            scenario: name.name().to_string(),
            mode: mode.name(),
            pass: false,
            criteria: Vec::new(),
            metrics: BTreeMap::new(),
            notes: Vec::new(),
            simulated_s: 0.0,
            wall_s: 0.0,
            real_time_factor: 0.0,
            runs: Vec::new(),
        }
    }

    /// How many criteria hold.
    pub fn held(&self) -> usize {
        self.criteria.iter().filter(|c| c.pass).count()
    }

    /// How many criteria fail, per kind of source ([`SourceKind::ALL`]'s order; kinds with
    /// none left out).
    pub fn failed_by_kind(&self) -> Vec<(SourceKind, usize)> {
        failed_by_kind(&self.criteria)
    }

    /// It fails, and only on bounds SDU assumed (none of the thesis's, a standard's, a
    /// datasheet's or the specification's).
    pub fn fails_only_on_assumed(&self) -> bool {
        let failed = self.failed_by_kind();
        !failed.is_empty() && failed.iter().all(|(k, _)| *k == SourceKind::Assumed)
    }

    /// The failures by kind as a reader's phrase (`1 thesis objective, 2 assumed`), or empty
    /// when every criterion holds; "only on assumed bounds" when that is so.
    pub fn failures_text(&self) -> String {
        if self.fails_only_on_assumed() {
            return "fails only on assumed bounds".to_string();
        }
        failures_text(&self.failed_by_kind())
    }

    fn metric(&mut self, key: &str, value: f64) {
        self.metrics.insert(key.to_string(), value);
    }

    fn check(&mut self, c: Criterion) {
        self.criteria.push(c);
    }

    fn note(&mut self, s: impl Into<String>) {
        self.notes.push(s.into());
    }
}

/// Progress: the scenario and the simulated time done so far out of the planned total.
pub trait Progress {
    /// Called now and then during a run.
    fn update(&mut self, scenario: ScenarioName, done_s: f64, total_s: f64);

    /// A scenario is over, finished or failed ([`crate::campaign::run_scenarios`] calls it
    /// after each); a display over several scenarios moves on to the next one's share.
    fn scenario_done(&mut self, _scenario: ScenarioName) {}

    /// A run of a scenario begins (`index`: its number within the scenario, from 0) — a
    /// recorder opens its file.
    fn run_begins(&mut self, _scenario: ScenarioName, _index: usize) {}

    /// A tick of the run is over (what the controller read and wrote: `rig`).
    fn tick(&mut self, _rig: &crate::Rig<'_>) {}

    /// The run is over.
    fn run_ends(&mut self) {}
}

/// No progress display.
pub struct NoProgress;

impl Progress for NoProgress {
    fn update(&mut self, _: ScenarioName, _: f64, _: f64) {}
}

/// Run one scenario on `setup` (the twin, controller, sensors and seed), checking the
/// design's `ratings`.
pub fn run(
    name: ScenarioName,
    setup: &SilSetup,
    ratings: &Ratings,
    mode: Mode,
    progress: &mut dyn Progress,
) -> Result<ScenarioOutcome, SilError> {
    let start = Instant::now();
    let mut out = ScenarioOutcome::new(name, mode);
    let mut ctx = common::Ctx::new(name, setup, ratings, mode, progress);
    match name {
        ScenarioName::Bump => bump::run(&mut ctx, &mut out)?,
        ScenarioName::Twist => twist::run(&mut ctx, &mut out)?,
        ScenarioName::LoadChange => load_change::run(&mut ctx, &mut out)?,
        ScenarioName::Accelerate => accelerate::run(&mut ctx, &mut out)?,
        ScenarioName::LateralDrift => lateral_drift::run(&mut ctx, &mut out)?,
        ScenarioName::IsoFloor => iso_floor::run(&mut ctx, &mut out)?,
        ScenarioName::FactoryFloor => factory_floor::run(&mut ctx, &mut out)?,
        ScenarioName::Faults => faults::run(&mut ctx, &mut out)?,
    }
    out.pass = !out.criteria.is_empty() && out.criteria.iter().all(|c| c.pass);
    out.simulated_s = ctx.simulated_s;
    out.wall_s = start.elapsed().as_secs_f64();
    out.real_time_factor = if out.wall_s > 0.0 {
        out.simulated_s / out.wall_s
    } else {
        f64::INFINITY
    };
    Ok(out)
}

/// The planned simulated time of a scenario \[s\] (for progress bars).
pub fn planned_s(name: ScenarioName, mode: Mode) -> f64 {
    match name {
        ScenarioName::Bump => bump::planned_s(mode),
        ScenarioName::Twist => twist::planned_s(mode),
        ScenarioName::LoadChange => load_change::planned_s(mode),
        ScenarioName::Accelerate => accelerate::planned_s(mode),
        ScenarioName::LateralDrift => lateral_drift::planned_s(mode),
        ScenarioName::IsoFloor => iso_floor::planned_s(mode),
        ScenarioName::FactoryFloor => factory_floor::planned_s(mode),
        ScenarioName::Faults => faults::planned_s(mode),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_four_significant_digits() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(22.0), "22");
        assert_eq!(num(2213.246), "2213");
        assert_eq!(num(5.9481), "5.948");
        assert_eq!(num(0.004), "0.004");
        assert_eq!(num(0.50612), "0.5061");
        assert_eq!(num(-17.851), "-17.85");
        assert_eq!(num(1.5e-5), "1.500e-5");
        assert_eq!(num(f64::INFINITY), "inf");
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn failures_are_counted_by_who_set_the_bound_and_assumed_only_is_said() {
        let c = |pass_value: f64, kind| {
            Criterion::new("c", Relation::AtMost, 1.0, pass_value, "-", kind, "s")
        };
        let mut o = ScenarioOutcome {
            scenario: "x".into(),
            mode: "reduced",
            pass: false,
            criteria: vec![
                c(2.0, SourceKind::Assumed),
                c(0.0, SourceKind::ThesisObjective),
                c(3.0, SourceKind::Assumed),
            ],
            metrics: Default::default(),
            notes: vec![],
            simulated_s: 0.0,
            wall_s: 0.0,
            real_time_factor: 0.0,
            runs: vec![],
        };
        assert_eq!(o.failed_by_kind(), vec![(SourceKind::Assumed, 2)]);
        assert!(o.fails_only_on_assumed());
        assert_eq!(o.failures_text(), "fails only on assumed bounds");
        o.criteria.push(c(5.0, SourceKind::Datasheet));
        assert!(!o.fails_only_on_assumed());
        assert_eq!(
            o.failed_by_kind(),
            vec![(SourceKind::Datasheet, 1), (SourceKind::Assumed, 2)]
        );
        assert_eq!(o.failures_text(), "failing: 1 datasheet rating, 2 assumed");
        // Every criterion holding: nothing to say.
        o.criteria.retain(|c| c.pass);
        assert!(o.failures_text().is_empty() && !o.fails_only_on_assumed());
    }

    #[test]
    fn the_iso_floor_summary_states_the_band_the_floor_excites() {
        // 2.83 cycles/m (the synthesised band's end) at the thesis's 1.3 m/s.
        let f_max_hz = sdu_sim::iso8608::DEFAULT_N_MAX_CYCLES_PER_M
            * sdu_control::vehicle::VehicleParams::THESIS
                .limits
                .max_speed_m_s;
        let text = ScenarioName::IsoFloor.summary();
        assert!(
            text.contains(&format!("{f_max_hz:.1} Hz")),
            "{f_max_hz} Hz: {text}"
        );
        assert!(text.contains("2.83 cycles/m"), "{text}");
    }

    #[test]
    fn the_factory_floor_summary_states_the_band_the_floor_excites() {
        use sdu_sim::factory_floor::{DEFAULT_PERIOD_M, DEFAULT_SHORTEST_WAVELENGTH_M};
        let v = sdu_control::vehicle::VehicleParams::THESIS
            .limits
            .max_speed_m_s;
        let text = ScenarioName::FactoryFloor.summary();
        let (f_lo, f_hi) = (v / DEFAULT_PERIOD_M, v / DEFAULT_SHORTEST_WAVELENGTH_M);
        assert!(
            text.contains(&format!(
                "wavelengths {DEFAULT_SHORTEST_WAVELENGTH_M}–{DEFAULT_PERIOD_M} m, {f_lo:.3}–{f_hi:.0} Hz"
            )),
            "{f_lo}–{f_hi} Hz: {text}"
        );
        assert!(
            text.contains(&format!("row {}", factory_floor::ROW)),
            "{text}"
        );
    }

    #[test]
    fn a_bound_prints_its_relation_and_number() {
        let c = Criterion::new(
            "comfort",
            Relation::AtMost,
            22.0,
            9.0,
            "m/s²",
            SourceKind::Assumed,
            "s",
        );
        assert_eq!(c.bound_text(), "≤ 22");
    }
}
