//! The argument grammar the commands share (concept, form, frame, road, the numeric run
//! options) and how a failed simulation or design computation is reported: one place, so
//! that no command imports another.

use crate::Failure;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use sdu_sil::scenario::ScenarioName;
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, SimError};
use std::net::SocketAddr;

/// A choice of the domain read by its name: the domain's `FromStr` reads it (its error lists
/// the names), and the names of its `ALL` are clap's possible values (the help lists them).
#[derive(Clone)]
pub struct NamedParser<T> {
    names: Vec<&'static str>,
    parse: fn(&str) -> Result<T, String>,
}

impl<T: Clone + Send + Sync + 'static> TypedValueParser for NamedParser<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        // clap's own reading of a `fn(&str) -> Result<T, String>`: its message names the
        // option and the value.
        self.parse.parse_ref(cmd, arg, value)
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(
            self.names
                .iter()
                .map(|n| clap::builder::PossibleValue::new(*n)),
        ))
    }
}

/// `--concept`: the names of `Concept::ALL`.
pub fn parse_concept() -> NamedParser<Concept> {
    NamedParser {
        names: Concept::ALL.map(Concept::name).to_vec(),
        parse: |s| s.parse(),
    }
}
/// `--form`: the names of `Form::ALL`.
pub fn parse_form() -> NamedParser<Form> {
    NamedParser {
        names: Form::ALL.map(Form::name).to_vec(),
        parse: |s| s.parse(),
    }
}
/// `--frame`: the names of `FrameKind::ALL`.
pub fn parse_frame() -> NamedParser<FrameKind> {
    NamedParser {
        names: FrameKind::ALL.map(FrameKind::name).to_vec(),
        parse: |s| s.parse(),
    }
}
pub fn parse_method(s: &str) -> Result<sdu_sim::method::Method, String> {
    s.parse().map_err(|e| format!("unknown method `{s}`; {e}"))
}

/// A length with its unit, `5mm` or `0.005m`, 0 or more, in metres.
pub fn parse_length_m(s: &str) -> Result<f64, String> {
    length_m(s, true)
}

/// A length with its unit, `5mm` or `0.005m`, above 0, in metres.
pub fn parse_length_above_zero_m(s: &str) -> Result<f64, String> {
    length_m(s, false)
}

fn length_m(s: &str, zero_ok: bool) -> Result<f64, String> {
    let t = s.trim();
    let (num, scale) = if let Some(n) = t.strip_suffix("mm") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix('m') {
        (n, 1.0)
    } else {
        return Err("give a length with its unit, e.g. 5mm or 0.005m".to_string());
    };
    num.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && (*v > 0.0 || (zero_ok && *v == 0.0)))
        .map(|v| v * scale)
        .ok_or_else(|| {
            format!(
                "`{}` is not a length {}",
                num.trim(),
                if zero_ok { "of 0 or more" } else { "above 0" }
            )
        })
}

/// A value of a typed choice key (`control.damping.law` and the others) by its name: the
/// error lists the names.
pub fn parse_choice<C: sdu_params::Choice + Send + Sync + 'static>(s: &str) -> Result<C, String> {
    let t = s.trim();
    C::NAMES
        .iter()
        .position(|n| *n == t)
        .and_then(C::from_index)
        .ok_or_else(|| format!("allowed {}", C::NAMES.join(", ")))
}

/// An ISO 8608 roughness class, `A`..`H`.
pub fn parse_roughness_class(s: &str) -> Result<sdu_sim::iso8608::RoughnessClass, String> {
    use sdu_sim::iso8608::RoughnessClass;
    s.parse::<RoughnessClass>().map_err(|_| {
        let letters: Vec<String> = RoughnessClass::ALL
            .iter()
            .map(|k| k.letter().to_string())
            .collect();
        format!("allowed {} (ISO 8608)", letters.join(", "))
    })
}

/// A `--corner` value: one corner of the vehicle, or all four.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CornerChoice {
    /// All four corners (in phase).
    All,
    /// One corner.
    One(sdu_sim::vehicle::Corner),
}

impl CornerChoice {
    /// The value as the user writes it.
    pub fn name(self) -> &'static str {
        match self {
            CornerChoice::All => "all",
            CornerChoice::One(c) => c.name(),
        }
    }
}

/// `fl`, `fr`, `rl`, `rr` or `all`, in any case.
pub fn parse_corner(s: &str) -> Result<CornerChoice, String> {
    use sdu_sim::vehicle::Corner;
    let name = s.trim().to_ascii_lowercase();
    if name == "all" {
        return Ok(CornerChoice::All);
    }
    Corner::ALL
        .into_iter()
        .find(|k| k.name() == name)
        .map(CornerChoice::One)
        .ok_or_else(|| format!("allowed {}, all", Corner::ALL.map(Corner::name).join(", ")))
}

/// A `--road` value: the text as given (for messages) and the floor it describes.
#[derive(Clone, Debug)]
pub struct RoadArg {
    /// The argument as given.
    pub text: String,
    /// The parsed floor.
    pub spec: RoadSpec,
}

/// Parse a `--road` value; the error omits the value, which clap names with the option.
pub fn parse_road(s: &str) -> Result<RoadArg, String> {
    s.parse()
        .map(|spec| RoadArg {
            text: s.to_string(),
            spec,
        })
        .map_err(|e: sdu_sim::road::RoadError| e.detail())
}

/// An unauthenticated endpoint's address (`run --udp`, `hil serve --listen`): loopback only
/// (127.0.0.1 or ::1), else bad input naming `flag`, what it serves, and the option that
/// allows more where there is one (`unless`). The one rule of every listening socket.
pub fn loopback_only(
    flag: &str,
    addr: std::net::SocketAddr,
    what: &str,
    unless: Option<&str>,
) -> Result<(), Failure> {
    if addr.ip().is_loopback() {
        return Ok(());
    }
    Err(Failure::input(anyhow::anyhow!(
        "{flag} {addr}: {what} is not authenticated; it binds to loopback only (127.0.0.1 or ::1){}",
        unless.map_or(String::new(), |u| format!(" unless {u} is given"))
    )))
}

/// Whether `e`, or a cause in its chain, is a strut model that cannot be built from the
/// configuration's values (`sdu_model::ModelError`: a load outside a datasheet table, a bad
/// floor parameter). Such a failure is bad input (exit 2) whichever command built the model
/// and however deep the error that carries it: the one judgement of `simulate`, `compare`,
/// `frequency`, `bench-test` and `identify` (the air spring's load table gave 2 from
/// `simulate` and 1 from `frequency`).
pub fn from_model_values(e: &(dyn std::error::Error + 'static)) -> bool {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if c.is::<sdu_model::ModelError>()
            || matches!(
                c.downcast_ref::<sdu_identify::FitError>(),
                Some(sdu_identify::FitError::Model(_))
            )
            || matches!(
                c.downcast_ref::<sdu_identify::BenchError>(),
                Some(sdu_identify::BenchError::Model(_))
            )
        {
            return true;
        }
        cause = c.source();
    }
    false
}

/// A failed simulation as the user sees it: bad input (exit 2) names the option and value it
/// came from; a run that failed exits 1.
pub fn sim_failure(e: SimError, road: &RoadArg) -> Failure {
    match e {
        SimError::Road(r) => {
            Failure::input(anyhow::anyhow!("--road `{}`: {}", road.text, r.detail()))
        }
        SimError::NotActuated { .. } => Failure::input(
            anyhow::Error::new(e).context("--actuate needs --concept oleo --form physical"),
        ),
        SimError::Schedule(s) => {
            use sdu_sim::actuation::ScheduleError;
            let flag = match s {
                ScheduleError::SameTime { .. }
                | ScheduleError::AfterEnd {
                    what: "actuator command",
                    ..
                } => "--actuate",
                _ => "--load",
            };
            Failure::input(anyhow::anyhow!("{flag}: {s}"))
        }
        SimError::Setting { .. } | SimError::Memory { .. } => {
            setting_failure(&e).unwrap_or_else(|| Failure::input(e))
        }
        SimError::Spec(_) => Failure::input(e),
        e if from_model_values(&e) => Failure::input(e),
        other => Failure::run(other),
    }
}

/// Failed design reports as the user sees them: a calculation that rejects its inputs is
/// bad input (exit 2); a failed bump simulation is a failed run (exit 1).
pub fn design_failure(e: sdu_assessment::design::DesignRunError) -> Failure {
    match e {
        sdu_assessment::design::DesignRunError::Design(_) => Failure::input(e),
        sdu_assessment::design::DesignRunError::Simulation(_) => Failure::run(e),
    }
}

/// Check the numeric options against the run settings' declarations (`sdu_sim::simulate`;
/// errors are bad input, exit 2, naming the option).
pub fn check_numbers(
    speed: f64,
    duration: f64,
    sample_rate: f64,
    rtol: f64,
) -> Result<(), Failure> {
    sdu_sim::simulate::check_settings(speed, duration, sample_rate, rtol)
        .map_err(|e| setting_failure(&e).unwrap_or_else(|| Failure::input(e)))
}

/// The option that sets a run setting.
fn flag_of(setting: &sdu_sim::simulate::Setting) -> &'static str {
    use sdu_sim::simulate::{DURATION, RTOL, SAMPLE_RATE, SPEED};
    [
        (&SPEED, "--speed"),
        (&DURATION, "--duration"),
        (&SAMPLE_RATE, "--sample-rate"),
        (&RTOL, "--rtol"),
    ]
    .into_iter()
    .find(|(s, _)| std::ptr::eq(*s, setting))
    .map_or("a run setting", |(_, f)| f)
}

/// A run setting's error as bad input naming its option; `None` for other errors.
fn setting_failure(e: &SimError) -> Option<Failure> {
    match e {
        SimError::Setting { setting, value } => Some(Failure::input(anyhow::anyhow!(
            "{} {}: allowed {} [{}] ({})",
            flag_of(setting),
            sdu_params::Num(*value),
            setting.range,
            setting.unit,
            setting.name
        ))),
        SimError::Memory {
            bytes,
            samples,
            max_sample_rate_hz,
        } => Some(Failure::input(anyhow::anyhow!(
            "the time series would take {:.2} GB ({samples} samples), over the budget of {:.2} GB: lower --sample-rate (at most {:.0} Hz for this --duration) or --duration",
            *bytes as f64 / 1e9,
            sdu_sim::simulate::SERIES_BUDGET_BYTES as f64 / 1e9,
            max_sample_rate_hz.floor()
        ))),
        _ => None,
    }
}

/// `--io modbus://HOST:PORT`: the URL as given and the first address it resolves to. The
/// error omits the flag and the value, which clap names.
pub fn parse_modbus_url(url: &str) -> Result<ModbusUrl, String> {
    let rest = url
        .strip_prefix("modbus://")
        .ok_or("expected modbus://HOST:PORT (the only transport is Modbus TCP)")?;
    let rest = rest.trim_end_matches('/');
    if !rest.contains(':') {
        return Err(
            "the port is missing (modbus://HOST:PORT; a PLC's MB_SERVER listens on 502)".into(),
        );
    }
    let port = rest.rsplit_once(':').map_or("", |(_, p)| p);
    match port.parse::<u16>() {
        Ok(p) if p >= 1 => {}
        _ => {
            return Err(format!(
                "port `{port}` is not a TCP port; allowed: 1 ..= 65535 (a PLC's MB_SERVER listens on 502)"
            ));
        }
    }
    let addr = std::net::ToSocketAddrs::to_socket_addrs(rest)
        .map_err(|e| e.to_string())?
        .next()
        .ok_or("the host resolves to no address")?;
    Ok(Given {
        text: url.to_string(),
        value: addr,
    })
}

/// A `--io` value: the URL as given (for messages) and its address.
pub type ModbusUrl = Given<SocketAddr>;

/// A value as the user wrote it (messages and echoes show the text) and as parsed.
#[derive(Clone, Debug)]
pub struct Given<T> {
    /// The argument as given.
    pub text: String,
    /// The parsed value.
    pub value: T,
}

impl<T> std::fmt::Display for Given<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// A clap value parser that keeps the text beside what `parse` makes of it.
pub fn given<T, E>(
    parse: fn(&str) -> Result<T, E>,
) -> impl Fn(&str) -> Result<Given<T>, E> + Clone + Send + Sync + 'static
where
    T: Clone + Send + Sync + 'static,
    E: 'static,
{
    move |s: &str| {
        parse(s).map(|value| Given {
            text: s.to_string(),
            value,
        })
    }
}

/// A `--scenario` value: one of `ScenarioName::ALL`, by name (any case). clap refuses any
/// other and lists the names.
pub fn scenario_parser() -> impl TypedValueParser<Value = ScenarioName> {
    PossibleValuesParser::new(ScenarioName::ALL.map(ScenarioName::name))
        .try_map(|s| ScenarioName::parse(&s.to_ascii_lowercase()).ok_or("not a scenario name"))
}

/// `sdu sil --scenario`: one scenario, or every one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioChoice {
    /// `all`: every scenario of `ScenarioName::ALL`, in that order.
    All,
    /// One scenario.
    One(ScenarioName),
}

impl ScenarioChoice {
    /// The scenarios chosen.
    pub fn names(self) -> Vec<ScenarioName> {
        match self {
            ScenarioChoice::All => ScenarioName::ALL.to_vec(),
            ScenarioChoice::One(n) => vec![n],
        }
    }
}

/// A `--scenario NAME|all` value: the names of `ScenarioName::ALL` and `all`, any case.
pub fn scenario_or_all_parser() -> impl TypedValueParser<Value = ScenarioChoice> {
    let names = ScenarioName::ALL
        .map(ScenarioName::name)
        .into_iter()
        .chain(["all"]);
    PossibleValuesParser::new(names).try_map(|s| {
        let s = s.to_ascii_lowercase();
        if s == "all" {
            return Ok(ScenarioChoice::All);
        }
        ScenarioName::parse(&s)
            .map(ScenarioChoice::One)
            .ok_or("not a scenario name")
    })
}

/// The scenarios a comma-separated `--scenario` list names, in the order given: `all` alone
/// (every scenario), or names with none twice. `flag` names the option in the message.
pub fn scenario_list(flag: &str, given: &[ScenarioChoice]) -> Result<Vec<ScenarioName>, String> {
    if given.len() > 1 && given.contains(&ScenarioChoice::All) {
        return Err(format!(
            "{flag}: `all` already names every scenario; give it alone, or a list of names"
        ));
    }
    let mut names = Vec::new();
    for c in given {
        for n in c.names() {
            if names.contains(&n) {
                return Err(format!("{flag}: `{}` is named twice", n.name()));
            }
            names.push(n);
        }
    }
    Ok(names)
}

/// A configuration key of the schema (`sdu config schema`); an unknown one is refused with
/// the closest key.
pub fn parse_key(s: &str) -> Result<&'static sdu_config::keys::KeyInfo, String> {
    let k = s.trim();
    sdu_config::keys::find(k).ok_or_else(|| {
        format!(
            "`{k}`: no such key{}; `sdu config schema` lists the keys",
            sdu_config::keys::suggest(k)
                .map(|h| format!(" (did you mean `{h}`?)"))
                .unwrap_or_default()
        )
    })
}

/// A constraint `METRIC<=VALUE` (also `>=`, `<`, `>`), as the study reads it; the error is
/// why, without the value (clap names the flag and the value).
pub fn parse_constraint(s: &str) -> Result<sdu_study::Constraint, String> {
    s.parse::<sdu_study::Constraint>().map_err(|e| match e {
        sdu_study::SweepError::BadConstraint { why, .. } => why,
        other => other.to_string(),
    })
}

/// A `--shard` value, `I/N` or `auto/N` (the index from the job scheduler, read when the
/// sweep starts).
pub fn parse_shard(s: &str) -> Result<sdu_study::ShardSpec, String> {
    s.parse::<sdu_study::ShardSpec>().map_err(|e| match e {
        sdu_study::SweepError::BadShard { why, .. } => why,
        other => other.to_string(),
    })
}
