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
    /// Plunger target \[steps\].
    Plunger(i64),
    /// Stepper driver enable.
    Stepper(bool),
}

/// A timed action.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ActuatorCommand {
    /// Time \[s\].
    pub t_s: f64,
    /// What.
    pub action: ActuatorAction,
}

/// A sprung-mass change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum LoadChange {
    /// Add (negative: remove) \[kg\].
    Add(f64),
    /// Set the sprung mass \[kg\].
    Set(f64),
}

/// A timed load change.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LoadStep {
    /// Time \[s\].
    pub t_s: f64,
    /// What.
    pub change: LoadChange,
}

pub use sdu_script::ScriptError;
use sdu_script::{on_off, parse_time, pieces, token};

fn error(what: &'static str, input: &str, byte: usize, message: String) -> ScriptError {
    ScriptError::at(what, input, byte, message)
}

/// Parse an `--actuate` script; plunger targets must lie in `0..=travel_steps`.
pub fn parse_actuation(
    input: &str,
    travel_steps: i64,
) -> Result<Vec<ActuatorCommand>, ScriptError> {
    parse_actuation_in(input, Some(travel_steps))
}

/// Parse an `--actuate` script's grammar alone: plunger targets must be whole numbers of 0
/// or more, the travel they must stay inside (`plunger.travel_m`, a configuration value) is
/// not checked. The first of two stages: the command line checks the grammar as it reads
/// its arguments, then [`parse_actuation`] with the configured travel.
pub fn parse_actuation_grammar(input: &str) -> Result<Vec<ActuatorCommand>, ScriptError> {
    parse_actuation_in(input, None)
}

fn parse_actuation_in(
    input: &str,
    travel_steps: Option<i64>,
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
                        "expected KEY=VALUE, found `{}`; keys: fill, vent, plunger, stepper",
                        token(action)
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
                "plunger" => match (value.parse::<i64>(), travel_steps) {
                    (Ok(n), Some(travel)) if (0..=travel).contains(&n) => {
                        ActuatorAction::Plunger(n)
                    }
                    (Ok(n), None) if n >= 0 => ActuatorAction::Plunger(n),
                    (Ok(n), Some(travel)) => {
                        return Err(error(
                            WHAT,
                            input,
                            v_at,
                            format!(
                                "plunger target {n} steps is beyond the travel: allowed 0 ..= {travel} steps"
                            ),
                        ));
                    }
                    (Ok(n), None) => {
                        return Err(error(
                            WHAT,
                            input,
                            v_at,
                            format!(
                                "plunger target {n} steps is below full open: allowed 0 ..= the travel (`plunger.travel_m`) in steps"
                            ),
                        ));
                    }
                    (Err(_), travel) => {
                        return Err(error(
                            WHAT,
                            input,
                            v_at,
                            format!(
                                "plunger target `{}` is not a whole number of steps (0 ..= {})",
                                token(value),
                                travel.map_or("the travel".to_string(), |t| t.to_string())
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
                            "unknown actuator `{}`; allowed: fill, vent, plunger, stepper",
                            token(other)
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
                format!("`{}` needs the unit kg, e.g. +100kg", token(rest)),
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
                    format!(
                        "`{}`: start with + (add), - (remove) or = (set)",
                        token(rest)
                    ),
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
                    format!("`{}` is not a non-negative mass in kg", token(digits)),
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

/// Scripts that parse but cannot apply to the run they are given to.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ScheduleError {
    /// A load step would leave a sprung mass outside the declared range.
    #[error(
        "load step at {t_s} s: the sprung mass would be {mass_kg} kg; allowed: {allowed} (`unit.sprung_mass_kg`)",
        t_s = sdu_params::Num(*t_s),
        mass_kg = sdu_params::Num(*mass_kg)
    )]
    Mass {
        /// When \[s\].
        t_s: f64,
        /// The mass it would leave \[kg\].
        mass_kg: f64,
        /// The declared range, as printed.
        allowed: String,
    },
    /// An event after the end of the run (it would be silently ignored).
    #[error(
        "{what} at {t_s} s is after the end of the run ({duration_s} s); lengthen the run or drop it",
        t_s = sdu_params::Num(*t_s),
        duration_s = sdu_params::Num(*duration_s)
    )]
    AfterEnd {
        /// `load step` or `actuator command`.
        what: &'static str,
        /// When \[s\].
        t_s: f64,
        /// The run's duration \[s\].
        duration_s: f64,
    },
    /// Two commands for one actuator at one instant (which one wins is not defined).
    #[error(
        "two `{actuator}` commands at {t_s} s; give each actuator one command per instant",
        t_s = sdu_params::Num(*t_s)
    )]
    SameTime {
        /// `fill`, `vent`, `plunger` or `stepper`.
        actuator: &'static str,
        /// When \[s\].
        t_s: f64,
    },
    /// Two load steps at one instant.
    #[error(
        "two load steps at {t_s} s; combine them into one",
        t_s = sdu_params::Num(*t_s)
    )]
    SameTimeLoad {
        /// When \[s\].
        t_s: f64,
    },
}

impl ActuatorAction {
    /// The actuator's name in the grammar.
    pub fn actuator(&self) -> &'static str {
        match self {
            ActuatorAction::Fill(_) => "fill",
            ActuatorAction::Vent(_) => "vent",
            ActuatorAction::Plunger(_) => "plunger",
            ActuatorAction::Stepper(_) => "stepper",
        }
    }
}

/// Check parsed (time-sorted) scripts against the run: every event inside `0..=duration_s`,
/// one command per actuator and one load step per instant, and the sprung mass after each
/// load step (from `base_mass_kg`) inside the declared range `mass`.
pub fn check_schedule(
    commands: &[ActuatorCommand],
    loads: &[LoadStep],
    base_mass_kg: f64,
    mass: &'static sdu_params::Leaf,
    duration_s: f64,
) -> Result<(), ScheduleError> {
    for (i, c) in commands.iter().enumerate() {
        if c.t_s > duration_s {
            return Err(ScheduleError::AfterEnd {
                what: "actuator command",
                t_s: c.t_s,
                duration_s,
            });
        }
        let twin = commands[..i]
            .iter()
            .any(|o| o.t_s == c.t_s && o.action.actuator() == c.action.actuator());
        if twin {
            return Err(ScheduleError::SameTime {
                actuator: c.action.actuator(),
                t_s: c.t_s,
            });
        }
    }
    let mut m = base_mass_kg;
    for (i, l) in loads.iter().enumerate() {
        if l.t_s > duration_s {
            return Err(ScheduleError::AfterEnd {
                what: "load step",
                t_s: l.t_s,
                duration_s,
            });
        }
        if i > 0 && loads[i - 1].t_s == l.t_s {
            return Err(ScheduleError::SameTimeLoad { t_s: l.t_s });
        }
        m = match l.change {
            LoadChange::Add(dm) => m + dm,
            LoadChange::Set(v) => v,
        };
        if !(m.is_finite() && mass.range.contains(m)) {
            return Err(ScheduleError::Mass {
                t_s: l.t_s,
                mass_kg: m,
                allowed: format!("{} [{}]", mass.allowed(), mass.unit),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mass_leaf() -> &'static sdu_params::Leaf {
        use sdu_params::Params;
        let p = sdu_model::UnitParams::default();
        sdu_params::lookup(p.fields(), "unit.sprung_mass_kg")
            .expect("declared")
            .2
    }

    #[test]
    fn a_schedule_that_cannot_apply_is_refused() {
        let leaf = mass_leaf();
        let (lo, hi) = (leaf.range.min, leaf.range.max);
        let ok = |a: &str, l: &str| {
            let a = parse_actuation(a, 250).expect("grammar");
            let l = parse_load(l).expect("grammar");
            check_schedule(&a, &l, 250.0, leaf, 2.0)
        };
        assert_eq!(
            ok(
                "0.1s:fill=on; 0.1s:vent=on; 2s:fill=off",
                "1s:+100kg; 2s:=250kg"
            ),
            Ok(())
        );
        // Removing more than is there: the issue's −1000 kg on 250 kg.
        let e = ok("", "0.1s:-1000kg").expect_err("negative mass");
        assert_eq!(
            e,
            ScheduleError::Mass {
                t_s: 0.1,
                mass_kg: -750.0,
                allowed: format!("{} [kg]", leaf.allowed())
            }
        );
        // The range is the declaration's, at both ends (checked cumulatively).
        assert!(ok("", &format!("1s:={hi}kg")).is_ok());
        assert!(ok("", &format!("1s:={hi}kg; 1.5s:+1kg")).is_err());
        assert!(ok("", &format!("1s:={lo}kg")).is_ok());
        assert!(ok("", &format!("1s:={}kg", lo * 0.5)).is_err());
        assert!(ok("", "1s:+1e308kg; 1.5s:+1e308kg").is_err());
        // Past the end.
        let e = ok("2.5s:fill=on", "").expect_err("late");
        assert!(
            e.to_string().contains("after the end of the run (2 s)"),
            "{e}"
        );
        assert!(ok("", "3s:+1kg").is_err());
        // Two commands for one actuator at one instant; different actuators are fine.
        let e = ok("0.5s:fill=on, fill=off", "").expect_err("twice");
        assert_eq!(
            e,
            ScheduleError::SameTime {
                actuator: "fill",
                t_s: 0.5
            }
        );
        assert!(ok("0.5s:fill=on; 500ms:fill=off", "").is_err());
        assert!(ok("", "1s:+1kg; 1s:+2kg").is_err());
    }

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
    fn the_grammar_alone_leaves_the_travel_to_the_configuration() {
        // Beyond a 250-step travel, but the grammar does not know the travel.
        let cmds = parse_actuation_grammar("0.5s:fill=on; 3s:plunger=300").expect("grammar");
        assert_eq!(
            cmds,
            parse_actuation("0.5s:fill=on; 3s:plunger=300", 300).expect("ok")
        );
        assert!(parse_actuation("0.5s:fill=on; 3s:plunger=300", 250).is_err());
        let e = parse_actuation_grammar("1s:plunger=-1").expect_err("negative");
        assert_eq!(e.column, 12, "{e}");
        assert!(e.to_string().contains("below full open"), "{e}");
        let e = parse_actuation_grammar("1s:plunger=x").expect_err("not a number");
        assert!(e.to_string().contains("(0 ..= the travel)"), "{e}");
        assert!(parse_actuation_grammar("0.5s:fill=onn").is_err());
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
