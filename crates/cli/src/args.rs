//! The argument grammar the commands share (concept, form, frame, road, the numeric run
//! options) and how a failed simulation or design computation is reported: one place, so
//! that no command imports another.

use crate::Failure;
use anyhow::anyhow;
use sdu_sim::{Concept, Form, FrameKind, RoadSpec, SimError};
use std::net::SocketAddr;

pub fn parse_concept(s: &str) -> Result<Concept, String> {
    s.parse()
}
pub fn parse_form(s: &str) -> Result<Form, String> {
    s.parse()
}
pub fn parse_frame(s: &str) -> Result<FrameKind, String> {
    s.parse()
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
        SimError::Model { .. } | SimError::Spec(_) => Failure::input(e),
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

/// `--io modbus://HOST:PORT` → the first address it resolves to.
pub fn parse_modbus_url(url: &str) -> Result<SocketAddr, Failure> {
    let rest = url.strip_prefix("modbus://").ok_or_else(|| {
        Failure::input(anyhow!(
            "--io {url:?}: expected modbus://HOST:PORT (the only transport is Modbus TCP)"
        ))
    })?;
    let rest = rest.trim_end_matches('/');
    if !rest.contains(':') {
        return Err(Failure::input(anyhow!(
            "--io {url:?}: the port is missing (modbus://HOST:PORT; a PLC's MB_SERVER listens on 502)"
        )));
    }
    let port = rest.rsplit_once(':').map_or("", |(_, p)| p);
    match port.parse::<u16>() {
        Ok(p) if p >= 1 => {}
        _ => {
            return Err(Failure::input(anyhow!(
                "--io {url:?}: port `{port}` is not a TCP port; allowed: 1 ..= 65535 (a PLC's MB_SERVER listens on 502)"
            )));
        }
    }
    std::net::ToSocketAddrs::to_socket_addrs(rest)
        .map_err(|e| Failure::input(anyhow!("--io {url:?}: {e}")))?
        .next()
        .ok_or_else(|| Failure::input(anyhow!("--io {url:?}: the host resolves to no address")))
}
