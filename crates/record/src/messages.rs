//! The recorded messages, each declared once: its fields (name, type, doc, serde form) and
//! each field's JSON-schema type on one row, from which the struct and its schema
//! ([`InputsMsg::schema`] and the others, written into the file for Foxglove and any other
//! reader) both follow — a field cannot be in one and not the other. A test checks each
//! schema against what serde writes.

use sdu_hal::{ChannelSet, UnitInputs, UnitOutputs};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// A message struct and its JSON schema from one declaration (module docs): each field is
/// `pub name: Type => schema,` after its doc and serde attributes.
macro_rules! recorded {
    (
        $(#[$outer:meta])*
        pub struct $name:ident {
            $(
                $(#[$attr:meta])*
                pub $field:ident: $ty:ty => $schema:expr,
            )*
        }
    ) => {
        $(#[$outer])*
        #[derive(Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $(
                $(#[$attr])*
                pub $field: $ty,
            )*
        }

        impl $name {
            /// The message's JSON schema (draft 2020-12): an object of its fields.
            pub fn schema() -> Value {
                let mut properties = serde_json::Map::new();
                $( properties.insert(stringify!($field).to_string(), $schema); )*
                json!({"type": "object", "properties": properties})
            }
        }
    };
}

/// A real number that may be `null` (not finite: `finite`).
fn real() -> Value {
    json!({"type": ["number", "null"]})
}

/// A real number that is always finite.
fn number() -> Value {
    json!({"type": "number"})
}

fn boolean() -> Value {
    json!({"type": "boolean"})
}

fn integer() -> Value {
    json!({"type": "integer"})
}

/// Four of `item`: FL, FR, RL, RR.
fn four(item: Value) -> Value {
    json!({"type": "array", "items": item, "minItems": 4, "maxItems": 4})
}

/// An object schema that may also be `null`.
fn nullable(mut object: Value) -> Value {
    object["type"] = json!(["object", "null"]);
    object
}

pub(crate) mod finite {
    //! A real number as JSON: finite as itself, anything else as `null` (read back as NaN).
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

recorded! {
    /// One unit's inputs as recorded.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct UnitInputsMsg {
        /// Stroke pot \[V\] (null: unreadable).
        #[serde(with = "finite")]
        pub pot_v: f64 => real(),
        /// An accelerometer is fitted.
        pub accel_fitted: bool => boolean(),
        /// Its output \[V\] (null: unreadable or not fitted).
        #[serde(with = "finite")]
        pub accel_v: f64 => real(),
        /// Hall edge count.
        pub hall_count: i32 => integer(),
        /// Stepper phase-origin monitor.
        pub stepper_monitor: bool => boolean(),
        /// Stepper alarm.
        pub stepper_alarm: bool => boolean(),
        /// VEC200 fault LED.
        pub motor_fault_led: bool => boolean(),
        /// Failed channels (bit n = channel n).
        pub io_errors: sdu_hal::ChannelSetBits => integer(),
    }
}

impl From<&UnitInputs> for UnitInputsMsg {
    fn from(u: &UnitInputs) -> Self {
        Self {
            pot_v: u.pot_v,
            accel_fitted: u.accel_v.is_some(),
            accel_v: u.accel_v.unwrap_or(f64::NAN),
            hall_count: u.hall_count,
            stepper_monitor: u.stepper_monitor,
            stepper_alarm: u.stepper_alarm,
            motor_fault_led: u.motor_fault_led,
            io_errors: u.io_errors.0,
        }
    }
}

impl From<&UnitInputsMsg> for UnitInputs {
    fn from(m: &UnitInputsMsg) -> Self {
        Self {
            pot_v: m.pot_v,
            accel_v: m.accel_fitted.then_some(m.accel_v),
            stepper_monitor: m.stepper_monitor,
            stepper_alarm: m.stepper_alarm,
            hall_count: m.hall_count,
            motor_fault_led: m.motor_fault_led,
            io_errors: ChannelSet(m.io_errors),
        }
    }
}

recorded! {
    /// One unit's outputs as recorded.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct UnitOutputsMsg {
        /// Stepper pulses this tick.
        pub stepper_pulses: u16 => integer(),
        /// Their rate \[steps/s\].
        #[serde(with = "finite")]
        pub stepper_rate_steps_per_s: f64 => real(),
        /// Stepper direction: closing.
        pub stepper_closing: bool => boolean(),
        /// Stepper driver enabled.
        pub stepper_enable: bool => boolean(),
        /// Fill valve open.
        pub fill_valve: bool => boolean(),
        /// Vent valve open.
        pub vent_valve: bool => boolean(),
        /// Throttle \[V\].
        #[serde(with = "finite")]
        pub throttle_v: f64 => real(),
        /// Motor reverse.
        pub motor_reverse: bool => boolean(),
        /// Brake LOW.
        pub brake_low: bool => boolean(),
        /// Brake HIGH.
        pub brake_high: bool => boolean(),
        /// E-lock.
        pub e_lock: bool => boolean(),
    }
}

impl From<&UnitOutputs> for UnitOutputsMsg {
    fn from(o: &UnitOutputs) -> Self {
        Self {
            stepper_pulses: o.stepper_pulses,
            stepper_rate_steps_per_s: o.stepper_rate_steps_per_s,
            stepper_closing: o.stepper_closing,
            stepper_enable: o.stepper_enable,
            fill_valve: o.fill_valve,
            vent_valve: o.vent_valve,
            throttle_v: o.throttle_v,
            motor_reverse: o.motor_reverse,
            brake_low: o.brake_low,
            brake_high: o.brake_high,
            e_lock: o.e_lock,
        }
    }
}

impl From<&UnitOutputsMsg> for UnitOutputs {
    fn from(m: &UnitOutputsMsg) -> Self {
        Self {
            stepper_pulses: m.stepper_pulses,
            stepper_rate_steps_per_s: m.stepper_rate_steps_per_s,
            stepper_closing: m.stepper_closing,
            stepper_enable: m.stepper_enable,
            fill_valve: m.fill_valve,
            vent_valve: m.vent_valve,
            throttle_v: m.throttle_v,
            motor_reverse: m.motor_reverse,
            brake_low: m.brake_low,
            brake_high: m.brake_high,
            e_lock: m.e_lock,
        }
    }
}

recorded! {
    /// A twist as recorded.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct TwistMsg {
        /// Forward \[m/s\].
        #[serde(with = "finite")]
        pub vx_m_s: f64 => real(),
        /// Leftward \[m/s\].
        #[serde(with = "finite")]
        pub vy_m_s: f64 => real(),
        /// Yaw rate \[rad/s\].
        #[serde(with = "finite")]
        pub wz_rad_s: f64 => real(),
    }
}

recorded! {
    /// `/sdu/inputs`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct InputsMsg {
        /// Tick number.
        pub tick: u64 => integer(),
        /// The time step the controller was given \[s\].
        pub dt_s: f64 => number(),
        /// FL, FR, RL, RR.
        pub units: [UnitInputsMsg; 4] => four(UnitInputsMsg::schema()),
        /// The frames were read this tick (schema 2; absent in a version 1 file, where every
        /// tick read: true). False on the ticks between exchanges (`sdu run --io-rate-hz`).
        #[serde(default = "read_this_tick")]
        pub fresh: bool => boolean(),
    }
}

/// A version 1 tick read its frames.
fn read_this_tick() -> bool {
    true
}

recorded! {
    /// `/sdu/command`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct CommandMsg {
        /// Tick number.
        pub tick: u64 => integer(),
        /// The command received this tick.
        pub command: Option<TwistMsg> => nullable(TwistMsg::schema()),
        /// E-stop chain open.
        pub estop: bool => boolean(),
        /// Start request.
        pub start: bool => boolean(),
        /// Stop request.
        pub stop: bool => boolean(),
        /// Reset request.
        pub reset: bool => boolean(),
        /// The PLC reports its watchdog tripped (the link's judgement; schema 2: absent in a
        /// version 1 file, which had no PLC supervision: false).
        #[serde(default)]
        pub plc_watchdog_tripped: bool => boolean(),
        /// The PLC's heartbeat echo lags beyond its bound (schema 2; absent: false).
        #[serde(default)]
        pub plc_heartbeat_lost: bool => boolean(),
    }
}

recorded! {
    /// `/sdu/outputs`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct OutputsMsg {
        /// Tick number.
        pub tick: u64 => integer(),
        /// FL, FR, RL, RR.
        pub units: [UnitOutputsMsg; 4] => four(UnitOutputsMsg::schema()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key serde writes is in the schema with a type that admits its value, and every
    /// key of the schema is written (draft 2020-12's `type`, `properties`, `items`).
    fn conforms(path: &str, value: &Value, schema: &Value) {
        let types: Vec<&str> = match &schema["type"] {
            Value::String(t) => vec![t.as_str()],
            Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
            other => panic!("{path}: no type in the schema: {other}"),
        };
        let kind = match value {
            Value::Null => "null",
            Value::Bool(_) => "boolean",
            Value::Number(n) if n.is_i64() || n.is_u64() => "integer",
            Value::Number(_) => "number",
            Value::String(_) => "string",
            Value::Array(_) => "array",
            Value::Object(_) => "object",
        };
        assert!(
            types.contains(&kind) || (kind == "integer" && types.contains(&"number")),
            "{path}: {value} is {kind}, the schema says {types:?}"
        );
        match value {
            Value::Object(fields) => {
                let props = schema["properties"].as_object().expect("properties");
                let written: Vec<&String> = fields.keys().collect();
                let declared: Vec<&String> = props.keys().collect();
                assert_eq!(written, declared, "{path}: the fields");
                for (k, v) in fields {
                    conforms(&format!("{path}.{k}"), v, &props[k]);
                }
            }
            Value::Array(items) => {
                assert_eq!(schema["minItems"], json!(items.len()), "{path}");
                for (i, v) in items.iter().enumerate() {
                    conforms(&format!("{path}[{i}]"), v, &schema["items"]);
                }
            }
            _ => {}
        }
    }

    #[test]
    fn each_schema_describes_exactly_what_serde_writes() {
        let mut unit = UnitInputs::at_rest(2.5);
        unit.accel_v = Some(f64::NAN);
        let mut units = [UnitInputsMsg::from(&unit); 4];
        units[1] = UnitInputsMsg::from(&UnitInputs::at_rest(f64::NAN));
        let inputs = InputsMsg {
            tick: 7,
            dt_s: 0.001,
            units,
            fresh: true,
        };
        let twist = TwistMsg {
            vx_m_s: 0.5,
            vy_m_s: f64::INFINITY,
            wz_rad_s: 0.0,
        };
        let command = |command| CommandMsg {
            tick: 7,
            command,
            estop: false,
            start: true,
            stop: false,
            reset: false,
            plc_watchdog_tripped: false,
            plc_heartbeat_lost: true,
        };
        let outputs = OutputsMsg {
            tick: 7,
            units: [UnitOutputsMsg::from(&UnitOutputs::IMMEDIATE_STOP); 4],
        };
        let json = |v: Result<Value, serde_json::Error>| v.expect("serialises");
        let written = [
            (
                "inputs",
                json(serde_json::to_value(inputs)),
                InputsMsg::schema(),
            ),
            (
                "command",
                json(serde_json::to_value(command(Some(twist)))),
                CommandMsg::schema(),
            ),
            (
                "command",
                json(serde_json::to_value(command(None))),
                CommandMsg::schema(),
            ),
            (
                "outputs",
                json(serde_json::to_value(outputs)),
                OutputsMsg::schema(),
            ),
        ];
        for (name, value, schema) in &written {
            conforms(name, value, schema);
        }
    }
}
