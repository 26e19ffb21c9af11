//! The recorded messages, each declared once: its fields (name, type, doc, serde form) and
//! each field's JSON-schema type on one row, from which the struct and its schema
//! ([`InputsMsg::schema`] and the others, written into the file for Foxglove and any other
//! reader) both follow — a field cannot be in one and not the other. A unit's inputs and
//! outputs are the hal's frames themselves, recorded as their columns (`sdu_hal::Recorded`,
//! from the hal's channel table): a new channel is recorded, and in the schema, without a
//! line here. A test checks each schema against what serde writes.

use sdu_hal::{ColumnKind, Recorded, UnitInputs, UnitOutputs};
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

/// A frame's schema: an object of its columns (the hal's channel table).
fn columns<T: Recorded>() -> Value {
    let mut properties = serde_json::Map::new();
    for c in T::COLUMNS {
        let kind = match c.kind {
            ColumnKind::Real => real(),
            ColumnKind::Bool => boolean(),
            ColumnKind::Integer => integer(),
        };
        properties.insert(c.name.to_string(), kind);
    }
    json!({"type": "object", "properties": properties})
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
        pub units: [UnitInputs; 4] => four(columns::<UnitInputs>()),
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
        pub units: [UnitOutputs; 4] => four(columns::<UnitOutputs>()),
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
        let mut units = [unit; 4];
        units[1] = UnitInputs::at_rest(f64::NAN);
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
            units: [UnitOutputs::IMMEDIATE_STOP; 4],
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

    /// The columns recorded since a later version (`since`): what a version 2 file lacks.
    fn newer_columns() -> Vec<&'static str> {
        let newer = |c: &&sdu_hal::Column| c.since.is_some();
        let inputs = UnitInputs::COLUMNS.iter().filter(newer);
        let outputs = UnitOutputs::COLUMNS.iter().filter(newer);
        inputs.chain(outputs).map(|c| c.name).collect()
    }

    /// `text` (a message as written) without the newer columns: `,"name":value` cut out (the
    /// values of a frame's columns are numbers, booleans or null, without a comma).
    fn without_newer(text: &str) -> String {
        let mut t = text.to_string();
        for name in newer_columns() {
            let key = format!(r#","{name}":"#);
            while let Some(at) = t.find(&key) {
                let rest = &t[at + key.len()..];
                let end = rest.find([',', '}']).expect("a value ends");
                t.replace_range(at..at + key.len() + end, "");
            }
        }
        t
    }

    /// A schema without the newer columns.
    fn schema_without_newer(mut schema: Value) -> Value {
        let props = &mut schema["properties"]["units"]["items"]["properties"];
        for name in newer_columns() {
            props.as_object_mut().map(|p| p.remove(name));
        }
        schema
    }

    /// The bytes a version 2 file holds, as the hand-written messages wrote them before the
    /// frames were recorded from the hal's channel table (schemas and one tick of
    /// `sdu sil --scenario faults --record`, copied from such a file): the change kept them.
    /// A column added since (`since` in the table) is left out of the comparison, and a
    /// version 2 message, which lacks it, still reads.
    #[test]
    fn the_schemas_and_a_tick_are_the_bytes_version_2_wrote() {
        let text =
            |v: &Value| serde_json::to_string(&schema_without_newer(v.clone())).expect("json");
        assert_eq!(
            text(&InputsMsg::schema()),
            r#"{"properties":{"dt_s":{"type":"number"},"fresh":{"type":"boolean"},"tick":{"type":"integer"},"units":{"items":{"properties":{"accel_fitted":{"type":"boolean"},"accel_v":{"type":["number","null"]},"hall_count":{"type":"integer"},"io_errors":{"type":"integer"},"motor_fault_led":{"type":"boolean"},"pot_v":{"type":["number","null"]},"stepper_alarm":{"type":"boolean"},"stepper_monitor":{"type":"boolean"}},"type":"object"},"maxItems":4,"minItems":4,"type":"array"}},"type":"object"}"#
        );
        assert_eq!(
            text(&OutputsMsg::schema()),
            r#"{"properties":{"tick":{"type":"integer"},"units":{"items":{"properties":{"brake_high":{"type":"boolean"},"brake_low":{"type":"boolean"},"e_lock":{"type":"boolean"},"fill_valve":{"type":"boolean"},"motor_reverse":{"type":"boolean"},"stepper_closing":{"type":"boolean"},"stepper_enable":{"type":"boolean"},"stepper_pulses":{"type":"integer"},"stepper_rate_steps_per_s":{"type":["number","null"]},"throttle_v":{"type":["number","null"]},"vent_valve":{"type":"boolean"}},"type":"object"},"maxItems":4,"minItems":4,"type":"array"}},"type":"object"}"#
        );
        let unit = UnitInputs {
            pot_v: 4.94993894993895,
            accel_v: Some(6.014652014652015),
            stepper_monitor: true,
            ..UnitInputs::REST
        };
        let mut lost = UnitInputs::lost(&unit);
        lost.io_errors = sdu_hal::ChannelSet(0x4001);
        let inputs = InputsMsg {
            tick: 0,
            dt_s: 0.001,
            units: [unit, lost, UnitInputs::at_rest(5.0), unit],
            fresh: true,
        };
        let unit_text = r#"{"pot_v":4.94993894993895,"accel_fitted":true,"accel_v":6.014652014652015,"hall_count":0,"stepper_monitor":true,"stepper_alarm":false,"motor_fault_led":false,"io_errors":0}"#;
        let want = format!(
            r#"{{"tick":0,"dt_s":0.001,"units":[{unit_text},{},{},{unit_text}],"fresh":true}}"#,
            r#"{"pot_v":null,"accel_fitted":true,"accel_v":null,"hall_count":0,"stepper_monitor":false,"stepper_alarm":true,"motor_fault_led":true,"io_errors":16385}"#,
            r#"{"pot_v":5.0,"accel_fitted":false,"accel_v":null,"hall_count":0,"stepper_monitor":false,"stepper_alarm":false,"motor_fault_led":false,"io_errors":0}"#,
        );
        assert_eq!(
            without_newer(&serde_json::to_string(&inputs).expect("json")),
            want
        );
        let back: InputsMsg = serde_json::from_str(&want).expect("reads back");
        assert_eq!(back.units[0], unit);
        assert!(back.units[1].pot_v.is_nan() && back.units[1].accel_v.is_some_and(f64::is_nan));
        assert_eq!(back.units[2], UnitInputs::at_rest(5.0));
        let out = UnitOutputs {
            stepper_rate_steps_per_s: 500.0,
            stepper_enable: true,
            brake_low: true,
            e_lock: true,
            ..UnitOutputs::OFF
        };
        let out_text = r#"{"stepper_pulses":0,"stepper_rate_steps_per_s":500.0,"stepper_closing":false,"stepper_enable":true,"fill_valve":false,"vent_valve":false,"throttle_v":0.0,"motor_reverse":false,"brake_low":true,"brake_high":false,"e_lock":true}"#;
        let outputs = OutputsMsg {
            tick: 0,
            units: [out; 4],
        };
        assert_eq!(
            without_newer(&serde_json::to_string(&outputs).expect("json")),
            format!(r#"{{"tick":0,"units":[{out_text},{out_text},{out_text},{out_text}]}}"#)
        );
    }

    /// A message with a column too many, one missing or one twice is refused, as serde's
    /// derive refused it (`deny_unknown_fields`, required fields).
    #[test]
    fn a_unit_with_an_unknown_missing_or_repeated_column_is_refused() {
        let good = r#"{"pot_v":5.0,"accel_fitted":false,"accel_v":null,"hall_count":-3,"stepper_monitor":false,"stepper_alarm":false,"motor_fault_led":false,"io_errors":0}"#;
        let u: UnitInputs = serde_json::from_str(good).expect("reads");
        assert_eq!(u.hall_count, -3);
        let err = |t: &str| {
            serde_json::from_str::<UnitInputs>(t)
                .expect_err(t)
                .to_string()
        };
        assert!(
            err(&good.replace(r#""io_errors":0"#, r#""io_errors":0,"strain_v":1.0"#))
                .contains("unknown field `strain_v`")
        );
        assert!(
            err(&good.replace(r#""hall_count":-3,"#, "")).contains("missing field `hall_count`")
        );
        assert!(
            err(&good.replace(r#""io_errors":0"#, r#""io_errors":0,"pot_v":1.0"#))
                .contains("duplicate field `pot_v`")
        );
        assert!(
            err(&good.replace(r#""hall_count":-3"#, r#""hall_count":3000000000"#))
                .contains("out of its field's range")
        );
    }
}
