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
    s.parse()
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

/// Check the numeric options (errors are bad input, exit 2).
pub fn check_numbers(
    speed: f64,
    duration: f64,
    sample_rate: f64,
    rtol: f64,
) -> Result<(), Failure> {
    let bad = |m: String| Err(Failure::input(anyhow::anyhow!(m)));
    if !(speed.is_finite() && speed > 0.0 && speed <= 20.0) {
        return bad(format!("--speed {speed}: allowed 0 < speed <= 20 m/s"));
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= 3600.0) {
        return bad(format!(
            "--duration {duration}: allowed 0 < duration <= 3600 s"
        ));
    }
    if !(sample_rate.is_finite() && (10.0..=1e6).contains(&sample_rate)) {
        return bad(format!(
            "--sample-rate {sample_rate}: allowed 10 ..= 1e6 Hz"
        ));
    }
    if duration * sample_rate > 2e7 {
        return bad(format!(
            "--duration × --sample-rate = {} samples: at most 2e7",
            duration * sample_rate
        ));
    }
    if !(rtol.is_finite() && (1e-13..=1e-2).contains(&rtol)) {
        return bad(format!("--rtol {rtol}: allowed 1e-13 ..= 1e-2"));
    }
    Ok(())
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
    std::net::ToSocketAddrs::to_socket_addrs(rest)
        .map_err(|e| Failure::input(anyhow!("--io {url:?}: {e}")))?
        .next()
        .ok_or_else(|| Failure::input(anyhow!("--io {url:?}: the host resolves to no address")))
}
