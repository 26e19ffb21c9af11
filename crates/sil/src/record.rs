//! The recorded trace of a run: body motion, contact forces, strut pressures, plunger and
//! valve states, wheel speeds and torques, controller state and faults, one row per record
//! period, with units in the column names (CSV).

use std::fmt::Write as _;
use std::path::Path;
use std::sync::OnceLock;

use sdu_model::CsvNumber;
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

    /// Write as CSV (header with units; every number as [`CsvNumber`], the one number
    /// format of SDU's CSVs), atomically: a temporary file in the same directory
    /// (`tempfile`), then a rename, so that a failure never leaves a half-written trace in
    /// place of an earlier one, and the temporary file is removed on every error.
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let mut tmp = sdu_files::temp_beside(path)?;
        {
            let mut w = csv::Writer::from_writer(tmp.as_file_mut());
            w.write_record(Self::names())?;
            let mut cell = String::with_capacity(32);
            for r in &self.rows {
                for &v in r {
                    cell.clear();
                    let _ = write!(cell, "{}", CsvNumber(v));
                    w.write_field(&cell)?;
                }
                w.write_record(None::<&[u8]>)?;
            }
            w.flush()?;
        }
        sdu_files::persist(tmp, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn write_csv_uses_csv_number_and_replaces_atomically() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("run.csv");
        std::fs::write(&path, "old").expect("old file");
        let vals = [
            0.1,
            1e-300,
            123456789.123,
            -0.0,
            3.0,
            f64::NAN,
            f64::INFINITY,
        ];
        let mut t = Trace::default();
        let mut row = [0.0; TRACE_COLUMNS];
        row[..vals.len()].copy_from_slice(&vals);
        t.rows.push(row);
        t.write_csv(&path).expect("write");
        let text = std::fs::read_to_string(&path).expect("read");
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(Trace::names().join(",").as_str()));
        let cells: Vec<&str> = lines.next().expect("row").split(',').collect();
        assert_eq!(cells.len(), TRACE_COLUMNS);
        let want: Vec<String> = vals.iter().map(|&v| CsvNumber(v).to_string()).collect();
        assert_eq!(&cells[..vals.len()], want.as_slice());
        assert_eq!(
            &cells[..vals.len()],
            ["0.1", "1e-300", "123456789.123", "-0", "3", "", ""]
        );
        assert_eq!(lines.next(), None);
        // Only the trace is left in the directory (no temporary file).
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["run.csv"]);
        // A directory that does not exist: an error, nothing written.
        assert!(t.write_csv(&dir.path().join("missing/run.csv")).is_err());
    }
}
