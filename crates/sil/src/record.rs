//! The recorded trace of a run: body motion, contact forces, strut pressures, plunger and
//! valve states, wheel speeds and torques, controller state and faults, one row per record
//! period, with units in the column names (CSV).

use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;

use sdu_sim::vehicle::Corner;

use crate::rig::Rig;

/// Vehicle-level columns.
const VEHICLE_COLUMNS: [&str; 21] = [
    "t_s",
    "x_m",
    "y_m",
    "z_m",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
    "v_forward_m_s",
    "v_left_m_s",
    "yaw_rate_rad_s",
    "az_cg_m_s2",
    "odometry_x_m",
    "odometry_y_m",
    "odometry_yaw_rad",
    "reference_vx_m_s",
    "reference_vy_m_s",
    "reference_wz_rad_s",
    "bus_current_a",
    "state_severity",
    "reaction_level",
    "payload_change_kg",
];

/// Per-corner columns (prefixed `fl_`, `fr_`, `rl_`, `rr_`).
const CORNER_COLUMNS: [&str; 14] = [
    "contact_force_n",
    "stroke_m",
    "gas_pressure_gauge_pa",
    "body_az_m_s2",
    "plunger_steps",
    "fill_open",
    "vent_open",
    "wheel_speed_rad_s",
    "wheel_target_rad_s",
    "motor_torque_n_m",
    "wheel_torque_n_m",
    "slipping",
    "pot_v",
    "fault_mask",
];

/// Number of columns.
pub const TRACE_COLUMNS: usize = VEHICLE_COLUMNS.len() + 4 * CORNER_COLUMNS.len();

/// A recorded run.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Rows, [`Trace::names`] order.
    pub rows: Vec<[f64; TRACE_COLUMNS]>,
}

impl Trace {
    /// Storage for `rows` rows.
    pub fn with_capacity(rows: usize) -> Self {
        Self {
            rows: Vec::with_capacity(rows),
        }
    }

    /// Column names with units.
    pub fn names() -> &'static [String] {
        static NAMES: OnceLock<Vec<String>> = OnceLock::new();
        NAMES.get_or_init(|| {
            let mut v: Vec<String> = VEHICLE_COLUMNS.iter().map(|s| (*s).to_string()).collect();
            for c in Corner::ALL {
                let p = c.name().to_ascii_lowercase();
                v.extend(CORNER_COLUMNS.iter().map(|s| format!("{p}_{s}")));
            }
            v
        })
    }

    /// Index of a column by name.
    pub fn index(name: &str) -> Option<usize> {
        Self::names().iter().position(|n| n == name)
    }

    /// One column's values (empty when the name is unknown).
    pub fn column(&self, name: &str) -> Vec<f64> {
        match Self::index(name) {
            Some(i) => self.rows.iter().map(|r| r[i]).collect(),
            None => Vec::new(),
        }
    }

    /// Append the rig's state after its last tick.
    pub fn push(&mut self, rig: &Rig<'_>) {
        let s = rig.signals();
        let st = rig.status();
        let mut r = [0.0; TRACE_COLUMNS];
        let v = [
            s.t_s,
            s.position_m[0],
            s.position_m[1],
            s.position_m[2],
            s.attitude_rad[0],
            s.attitude_rad[1],
            s.attitude_rad[2],
            s.body_velocity_m_s[0],
            s.body_velocity_m_s[1],
            s.angular_velocity_rad_s[2],
            s.acceleration_m_s2[2],
            st.odometry.pose.x_m,
            st.odometry.pose.y_m,
            st.odometry.pose.yaw_rad,
            st.twist_reference.vx_m_s,
            st.twist_reference.vy_m_s,
            st.twist_reference.wz_rad_s,
            s.bus_current_a,
            f64::from(st.state.severity()),
            f64::from(st.reaction as u8),
            rig.payload_kg(),
        ];
        r[..v.len()].copy_from_slice(&v);
        let inputs = rig.unit_inputs();
        for c in Corner::ALL {
            let i = c.index();
            let cs = &s.corners[i];
            let hw = rig.corner(c);
            let mask = rig
                .controller()
                .unit(i)
                .map(|u| u.faults().active().fold(0u32, |m, f| m | 1 << (f as u32)))
                .unwrap_or(0);
            let row = [
                cs.contact_force_n,
                cs.stroke_m,
                cs.gas_pressure_gauge_pa,
                cs.body_corner_az_m_s2,
                hw.strut.position_steps() as f64,
                f64::from(u8::from(hw.strut.fill_open())),
                f64::from(u8::from(hw.strut.vent_open())),
                cs.wheel_speed_rad_s,
                st.wheel_targets_rad_s[i],
                cs.motor_torque_n_m,
                cs.wheel_torque_n_m,
                f64::from(u8::from(cs.slipping)),
                inputs[i].pot_v,
                f64::from(mask),
            ];
            let o = VEHICLE_COLUMNS.len() + i * CORNER_COLUMNS.len();
            r[o..o + row.len()].copy_from_slice(&row);
        }
        self.rows.push(r);
    }

    /// Write as CSV (header with units), atomically (temp file, then rename).
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let tmp = path.with_extension("csv.tmp");
        {
            let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
            writeln!(w, "{}", Self::names().join(","))?;
            for r in &self.rows {
                let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
                writeln!(w, "{}", line.join(","))?;
            }
            w.flush()?;
        }
        std::fs::rename(&tmp, path)
    }
}
