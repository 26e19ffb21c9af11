//! Actuator scripts (`--actuate`) and load steps (`--load`) for the oleo strut twin.
//!
//! ## `--actuate` grammar
//! ```text
//! script  := item (';' item)*
//! item    := TIME ':' action (',' action)*
//! TIME    := number ('s' | 'ms')          e.g. 0.5s, 250ms
//! action  := 'fill=' ('on'|'off')         fill valve (reservoir → strut)
//!          | 'vent=' ('on'|'off')         vent valve (strut → atmosphere)
//!          | 'plunger=' STEPS             plunger target in steps from full open (0 ..= travel)
//!          | 'stepper=' ('on'|'off')      stepper driver enable (off also resets its alarm)
//! ```
//! Example: `0.5s:fill=on; 2.5s:fill=off; 3s:plunger=150`. Whitespace is ignored. Commands
//! act at their time; the valves then open/close after their switching delays and the
//! plunger moves at the stepper's rate limit and ramp.
//!
//! ## `--load` grammar
//! ```text
//! steps := step (';' step)*
//! step  := TIME ':' ('+' | '-' | '=') MASS 'kg'
//! ```
//! `+`/`-` add to or remove from the sprung mass, `=` sets it; e.g. `1s:+100kg; 4s:=250kg`.
//!
//! Errors name the 1-based column in the string and show it.

use serde::Serialize;

/// One actuator action.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum ActuatorAction {
    /// Fill valve on/off.
    Fill(bool),
    /// Vent valve on/off.
    Vent(bool),
    /// Plunger target [steps].
    Plunger(i64),
    /// Stepper driver enable.
    Stepper(bool),
}

/// A timed action.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ActuatorCommand {
    /// Time [s].
    pub t_s: f64,
    /// What.
    pub action: ActuatorAction,
}

/// A sprung-mass change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum LoadChange {
    /// Add (negative: remove) [kg].
    Add(f64),
    /// Set the sprung mass [kg].
    Set(f64),
}

/// A timed load change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LoadStep {
    /// Time [s].
    pub t_s: f64,
    /// What.
    pub change: LoadChange,
}

pub use sdu_script::ScriptError;
use sdu_script::{on_off, parse_time, pieces};

fn error(what: &'static str, input: &str, byte: usize, message: String) -> ScriptError {
    ScriptError::at(what, input, byte, message)
}

/// Parse an `--actuate` script; plunger targets must lie in `0..=travel_steps`.
pub fn parse_actuation(
    input: &str,
    travel_steps: i64,
) -> Result<Vec<ActuatorCommand>, ScriptError> {
    const WHAT: &str = "actuation script";
    let mut out = Vec::new();
    for (at, item) in pieces(input, 0, ';') {
        if item.is_empty() {
            continue;
        }
        let Some(colon) = item.find(':') else {
            return Err(error(
                WHAT,
                input,
                at,
                "expected TIME:ACTION, e.g. 0.5s:fill=on".into(),
            ));
        };
        let t = parse_time(WHAT, input, at, item[..colon].trim())?;
        for (a_at, action) in pieces(&item[colon + 1..], at + colon + 1, ',') {
            let Some(eq) = action.find('=') else {
                return Err(error(
                    WHAT,
                    input,
                    a_at,
                    format!(
                        "expected KEY=VALUE, found `{action}`; keys: fill, vent, plunger, stepper"
                    ),
                ));
            };
            let key = action[..eq].trim();
            let value = action[eq + 1..].trim();
            let v_at =
                a_at + eq + 1 + (action[eq + 1..].len() - action[eq + 1..].trim_start().len());
            let act = match key {
                "fill" => ActuatorAction::Fill(on_off(WHAT, input, v_at, value)?),
                "vent" => ActuatorAction::Vent(on_off(WHAT, input, v_at, value)?),
                "stepper" => ActuatorAction::Stepper(on_off(WHAT, input, v_at, value)?),
                "plunger" => match value.parse::<i64>() {
                    Ok(n) if (0..=travel_steps).contains(&n) => ActuatorAction::Plunger(n),
                    Ok(n) => {
                        return Err(error(
                            WHAT,
                            input,
                            v_at,
                            format!(
                                "plunger target {n} steps is beyond the travel: allowed 0 ..= {travel_steps} steps"
                            ),
                        ));
                    }
                    Err(_) => {
                        return Err(error(
                            WHAT,
                            input,
                            v_at,
                            format!(
                                "plunger target `{value}` is not a whole number of steps (0 ..= {travel_steps})"
                            ),
                        ));
                    }
                },
                other => {
                    return Err(error(
                        WHAT,
                        input,
                        a_at,
                        format!(
                            "unknown actuator `{other}`; allowed: fill, vent, plunger, stepper"
                        ),
                    ));
                }
            };
            out.push(ActuatorCommand {
                t_s: t,
                action: act,
            });
        }
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(out)
}

/// Parse a `--load` script.
pub fn parse_load(input: &str) -> Result<Vec<LoadStep>, ScriptError> {
    const WHAT: &str = "load script";
    let mut out = Vec::new();
    for (at, item) in pieces(input, 0, ';') {
        if item.is_empty() {
            continue;
        }
        let Some(colon) = item.find(':') else {
            return Err(error(
                WHAT,
                input,
                at,
                "expected TIME:±MASSkg, e.g. 1s:+100kg".into(),
            ));
        };
        let t = parse_time(WHAT, input, at, item[..colon].trim())?;
        let rest = item[colon + 1..].trim();
        let r_at =
            at + colon + 1 + (item[colon + 1..].len() - item[colon + 1..].trim_start().len());
        let Some(num) = rest.strip_suffix("kg") else {
            return Err(error(
                WHAT,
                input,
                r_at,
                format!("`{rest}` needs the unit kg, e.g. +100kg"),
            ));
        };
        let (kind, digits) = match num.chars().next() {
            Some('+') => ('+', &num[1..]),
            Some('-') => ('-', &num[1..]),
            Some('=') => ('=', &num[1..]),
            _ => {
                return Err(error(
                    WHAT,
                    input,
                    r_at,
                    format!("`{rest}`: start with + (add), - (remove) or = (set)"),
                ));
            }
        };
        let v = match digits.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => v,
            _ => {
                return Err(error(
                    WHAT,
                    input,
                    r_at + 1,
                    format!("`{digits}` is not a non-negative mass in kg"),
                ));
            }
        };
        let change = match kind {
            '+' => LoadChange::Add(v),
            '-' => LoadChange::Add(-v),
            _ => LoadChange::Set(v),
        };
        out.push(LoadStep { t_s: t, change });
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_documented_example() {
        let s = parse_actuation("0.5s:fill=on; 2.5s:fill=off; 3s:plunger=150", 250).expect("valid");
        assert_eq!(s.len(), 3);
        assert_eq!(
            s[0],
            ActuatorCommand {
                t_s: 0.5,
                action: ActuatorAction::Fill(true)
            }
        );
        assert_eq!(s[2].action, ActuatorAction::Plunger(150));
        let s = parse_actuation("250ms: vent=on, plunger=0", 250).expect("valid");
        assert_eq!(s.len(), 2);
        assert!((s[0].t_s - 0.25).abs() < 1e-15);
    }

    #[test]
    fn errors_name_the_column() {
        let e = parse_actuation("0.5s:fill=onn", 250).expect_err("bad");
        assert_eq!(e.column, 11, "{e}");
        assert!(e.to_string().contains("expected `on` or `off`"));
        let e = parse_actuation("0.5s:fill=on; 3s:plunger=300", 250).expect_err("beyond");
        assert_eq!(e.column, 26, "{e}");
        assert!(e.to_string().contains("0 ..= 250"));
        let e = parse_actuation("0.5:fill=on", 250).expect_err("unit");
        assert_eq!(e.column, 1);
        let e = parse_actuation("1s:valve=on", 250).expect_err("key");
        assert!(
            e.to_string()
                .contains("allowed: fill, vent, plunger, stepper")
        );
        assert!(parse_actuation("1s fill=on", 250).is_err());
    }

    #[test]
    fn errors_name_the_script_not_an_option() {
        let e = parse_actuation("0.5s:fill=onn", 250).expect_err("bad");
        assert_eq!(
            e.to_string(),
            "actuation script \"0.5s:fill=onn\": at column 11: expected `on` or `off`, found `onn`\n  0.5s:fill=onn\n            ^"
        );
        assert_eq!(
            e.detail(),
            "at column 11: expected `on` or `off`, found `onn`\n  0.5s:fill=onn\n            ^"
        );
        let e = parse_load("1s:100kg").expect_err("sign");
        assert!(
            e.to_string()
                .starts_with("load script \"1s:100kg\": at column 4"),
            "{e}"
        );
        assert!(!e.to_string().contains("--"), "{e}");
    }

    #[test]
    fn load_steps() {
        let s = parse_load("1s:+100kg; 4s:=250kg; 2s:-20kg").expect("valid");
        assert_eq!(s[0].change, LoadChange::Add(100.0));
        assert_eq!(s[1].change, LoadChange::Add(-20.0));
        assert_eq!(s[2].change, LoadChange::Set(250.0));
        let e = parse_load("1s:+100").expect_err("unit");
        assert_eq!(e.column, 4);
        let e = parse_load("1s:+abckg").expect_err("number");
        assert_eq!(e.column, 5);
        assert!(parse_load("-1s:+1kg").is_err());
    }
}
