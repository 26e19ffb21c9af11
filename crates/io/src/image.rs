//! The I/O image codec: the four units' frames and the vehicle words to and from the
//! registers of the map (a unit's block by the map's own codec, `map.rs`, beside the
//! block's offsets and bits), with no protocol in sight (the Modbus client moves the words; the
//! HIL server and the tests use the same codec from the PLC's side).
//!
//! Fail-safe decoding: an analogue raw value above `raw_max_valid` (the S7 overflow 32767
//! is what a wire break reads as) or below 0 gives `NaN` and the channel in `io_errors`, as
//! does a channel the PLC flags in the unit's diagnostics word. Encoding refuses what the
//! PLC cannot represent (a throttle outside 0..full scale, a pulse rate beyond 65535) by
//! writing the safe value (0) and reporting the channel.
//!
//! Word and byte order (`io.map.word_order`, `io.map.byte_order`) are applied here, on
//! both sides and in both directions, so that the client, the HIL server and the test
//! peers cannot disagree about them.

use crate::map::{RegisterMap, UNITS, bit, set_bit};
use sdu_hal::{ChannelSet, UnitInputs, UnitOutputs};

pub use sdu_hal::PanelInputs;

/// The PLC's own state, from the input image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PlcState {
    /// The PLC's watchdog has tripped: it holds the outputs at zero.
    pub watchdog_tripped: bool,
    /// The last heartbeat the PLC saw.
    pub heartbeat_echo: u16,
}

/// Everything the input image holds, decoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// The four units' frames, FL, FR, RL, RR.
    pub units: [UnitInputs; UNITS],
    /// Operator panel and safety relay.
    pub panel: PanelInputs,
    /// The PLC's state.
    pub plc: PlcState,
}

impl RegisterMap {
    /// Decode the input image `regs` (starting at register `start`). `accel_fitted`: read
    /// the accelerometer (else `accel_v` is `None`). A register outside `regs` reads as a
    /// failed channel.
    pub fn decode_inputs(&self, start: u16, regs: &[u16], accel_fitted: bool) -> Inputs {
        let word = |addr: u32| -> Option<u16> {
            let i = addr.checked_sub(u32::from(start))? as usize;
            regs.get(i).map(|&w| self.byte_order.apply(w))
        };
        let vi = &self.vehicle_inputs;
        let b = &self.bits;
        let vin = |off: u16| word(u32::from(self.inputs_start) + u32::from(off));
        let status = vin(vi.plc_status).unwrap_or(0);
        let panel_word = vin(vi.panel);
        let panel = match panel_word {
            Some(w) => PanelInputs {
                estop_open: bit(w, b.estop_open),
                start: bit(w, b.start),
                stop: bit(w, b.stop),
                reset: bit(w, b.reset),
            },
            // Unreadable panel: the e-stop chain counts as open (fail safe).
            None => PanelInputs {
                estop_open: true,
                ..PanelInputs::default()
            },
        };
        let plc = PlcState {
            watchdog_tripped: bit(status, b.watchdog_tripped),
            heartbeat_echo: vin(vi.heartbeat_echo).unwrap_or(0),
        };
        let mut units = [UnitInputs::at_rest(f64::NAN); UNITS];
        for (u, f) in units.iter_mut().enumerate() {
            *f = self.decode_unit_inputs(|off| word(self.unit_input(u, off)), accel_fitted);
        }
        Inputs { units, panel, plc }
    }

    /// Encode the four units' outputs and the heartbeat into the output image `regs`
    /// (starting at register `start`, already sized to the image). Returns, per unit, the
    /// channels that could not be represented (written as 0 instead).
    pub fn encode_outputs(
        &self,
        start: u16,
        regs: &mut [u16],
        outputs: &[UnitOutputs; UNITS],
        heartbeat: u16,
    ) -> [ChannelSet; UNITS] {
        let order = self.byte_order;
        let mut put = |addr: u32, v: u16| {
            if let Some(r) = addr
                .checked_sub(u32::from(start))
                .and_then(|i| regs.get_mut(i as usize))
            {
                *r = order.apply(v);
            }
        };
        put(
            u32::from(self.outputs_start) + u32::from(self.vehicle_outputs.heartbeat),
            heartbeat,
        );
        let mut failed = [ChannelSet::EMPTY; UNITS];
        for (u, o) in outputs.iter().enumerate() {
            failed[u] = self.encode_unit_outputs(o, |off, v| put(self.unit_output(u, off), v));
        }
        failed
    }

    /// Decode an output image (the PLC's side: what the HIL server and a test peer apply).
    pub fn decode_outputs(&self, start: u16, regs: &[u16]) -> ([UnitOutputs; UNITS], u16) {
        let word = |addr: u32| -> u16 {
            addr.checked_sub(u32::from(start))
                .and_then(|i| regs.get(i as usize))
                .map_or(0, |&w| self.byte_order.apply(w))
        };
        let heartbeat =
            word(u32::from(self.outputs_start) + u32::from(self.vehicle_outputs.heartbeat));
        let mut out = [UnitOutputs::OFF; UNITS];
        for (u, o) in out.iter_mut().enumerate() {
            *o = self.decode_unit_outputs(|off| word(self.unit_output(u, off)));
        }
        (out, heartbeat)
    }

    /// Encode an input image (the PLC's side).
    pub fn encode_inputs(&self, start: u16, regs: &mut [u16], inputs: &Inputs) {
        let order = self.byte_order;
        let mut put = |addr: u32, v: u16| {
            if let Some(r) = addr
                .checked_sub(u32::from(start))
                .and_then(|i| regs.get_mut(i as usize))
            {
                *r = order.apply(v);
            }
        };
        let vi = &self.vehicle_inputs;
        let b = &self.bits;
        let vin = |off: u16| u32::from(self.inputs_start) + u32::from(off);
        let mut status = 0;
        set_bit(&mut status, b.watchdog_tripped, inputs.plc.watchdog_tripped);
        put(vin(vi.plc_status), status);
        put(vin(vi.heartbeat_echo), inputs.plc.heartbeat_echo);
        let mut panel = 0;
        set_bit(&mut panel, b.estop_open, inputs.panel.estop_open);
        set_bit(&mut panel, b.start, inputs.panel.start);
        set_bit(&mut panel, b.stop, inputs.panel.stop);
        set_bit(&mut panel, b.reset, inputs.panel.reset);
        put(vin(vi.panel), panel);
        for (u, f) in inputs.units.iter().enumerate() {
            self.encode_unit_inputs(f, |off, v| put(self.unit_input(u, off), v));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{ByteOrder, WordOrder, diagnostics_word};
    use sdu_hal::Channel;

    fn map() -> RegisterMap {
        let mut m = RegisterMap::default();
        m.analog.raw_full_scale = 27648;
        m.analog.full_scale_v = 10.0;
        m.analog.raw_max_valid = 32511;
        m
    }

    #[test]
    fn s7_analogue_values() {
        let m = map();
        assert_eq!(m.raw_to_v(27648), Some(10.0));
        assert_eq!(m.raw_to_v(0), Some(0.0));
        assert_eq!(m.raw_to_v(13824), Some(5.0));
        assert!(m.raw_to_v(32511).is_some_and(|v| v > 11.75 && v < 11.76));
        assert_eq!(m.raw_to_v(32767), None, "overflow / wire break");
        assert_eq!(m.raw_to_v(0xFFFF), None, "negative");
        assert_eq!(m.v_to_raw(10.0), Some(27648));
        assert_eq!(m.v_to_raw(2.5), Some(6912));
        assert_eq!(m.v_to_raw(10.001), None);
        assert_eq!(m.v_to_raw(-0.1), None);
        assert_eq!(m.v_to_raw(f64::NAN), None);
    }

    #[test]
    fn a_channel_the_plc_flags_is_a_failed_channel_with_its_safe_value() {
        let m = map();
        // Every offset 0 of a map of zeros is one register: build a real layout instead.
        let mut m2 = m;
        m2.unit_inputs_first = 4;
        m2.unit_inputs_stride = 8;
        m2.vehicle_inputs.heartbeat_echo = 1;
        m2.vehicle_inputs.panel = 2;
        m2.unit_inputs.accel = 1;
        m2.unit_inputs.hall = 2;
        m2.unit_inputs.status = 4;
        m2.unit_inputs.diagnostics = 5;
        let mut regs = [0u16; 40];
        regs[4] = 13824; // fl pot = 5 V
        regs[4 + 5] = diagnostics_word(ChannelSet::EMPTY.with(Channel::Pot)); // ... flagged by the PLC
        regs[12] = 32767; // fr pot: wire break
        let got = m2.decode_inputs(0, &regs, false);
        assert!(got.units[0].pot_v.is_nan());
        assert!(got.units[0].io_errors.contains(Channel::Pot));
        assert!(got.units[1].pot_v.is_nan());
        assert!(got.units[1].io_errors.contains(Channel::Pot));
        assert_eq!(got.units[2].pot_v, 0.0);
        assert!(got.units[2].io_errors.is_empty());
        // Registers missing from the image: failed, alarms active, e-stop chain open.
        let short = m2.decode_inputs(0, &regs[..2], false);
        assert!(short.panel.estop_open);
        assert!(short.units[3].stepper_alarm && short.units[3].io_errors.contains(Channel::Hall));
    }

    /// The default layout (`thesis-unit.toml`'s: the map's declared defaults) in the given
    /// word and byte orders.
    fn layout(word_order: WordOrder, byte_order: ByteOrder) -> RegisterMap {
        let m = RegisterMap {
            word_order,
            byte_order,
            ..RegisterMap::THESIS
        };
        m.validate().expect("the default layout");
        m
    }

    const ORDERS: [(WordOrder, ByteOrder); 4] = [
        (WordOrder::HighFirst, ByteOrder::BigEndian),
        (WordOrder::LowFirst, ByteOrder::BigEndian),
        (WordOrder::HighFirst, ByteOrder::Swapped),
        (WordOrder::LowFirst, ByteOrder::Swapped),
    ];

    #[test]
    fn both_images_round_trip_in_every_word_and_byte_order() {
        let mut inputs = Inputs {
            units: [UnitInputs::at_rest(2.5); UNITS],
            panel: PanelInputs {
                estop_open: false,
                start: true,
                stop: false,
                reset: true,
            },
            plc: PlcState {
                watchdog_tripped: true,
                heartbeat_echo: 0xBEEF,
            },
        };
        for (u, f) in inputs.units.iter_mut().enumerate() {
            // Counts whose words and bytes all differ, one of them negative.
            f.hall_count = [0x1234_5678, -0x0102_0304, 70_000, -1][u];
            f.accel_v = Some(1.25 * u as f64);
            f.stepper_alarm = u % 2 == 1;
            f.motor_fault_led = u == 2;
        }
        let mut outputs = [UnitOutputs::IMMEDIATE_STOP; UNITS];
        outputs[1].stepper_pulses = 0x0302;
        outputs[1].stepper_rate_steps_per_s = 1500.0;
        outputs[1].stepper_closing = true;
        outputs[2].fill_valve = true;
        outputs[3].throttle_v = 7.5;
        outputs[3].e_lock = true;
        for (wo, bo) in ORDERS {
            let m = layout(wo, bo);
            let (ins, outs) = m.images();
            let mut regs = vec![0u16; ins.count as usize];
            m.encode_inputs(0, &mut regs, &inputs);
            let got = m.decode_inputs(0, &regs, true);
            assert_eq!(got.panel, inputs.panel, "{wo:?} {bo:?}");
            assert_eq!(got.plc, inputs.plc, "{wo:?} {bo:?}");
            for (g, w) in got.units.iter().zip(&inputs.units) {
                assert_eq!(g.hall_count, w.hall_count, "{wo:?} {bo:?}");
                assert!((g.pot_v - w.pot_v).abs() < 1e-3, "{wo:?} {bo:?}");
                assert!((g.accel_v.unwrap_or(f64::NAN) - w.accel_v.unwrap_or(0.0)).abs() < 1e-3);
                assert_eq!(
                    (g.stepper_alarm, g.motor_fault_led, g.io_errors),
                    (w.stepper_alarm, w.motor_fault_led, ChannelSet::EMPTY),
                    "{wo:?} {bo:?}"
                );
            }
            let mut out = vec![0u16; outs.count as usize];
            let failed = m.encode_outputs(40, &mut out, &outputs, 0x0102);
            assert!(failed.iter().all(|f| f.is_empty()));
            let (back, hb) = m.decode_outputs(40, &out);
            assert_eq!(hb, 0x0102, "{wo:?} {bo:?}");
            for (g, w) in back.iter().zip(&outputs) {
                assert!((g.throttle_v - w.throttle_v).abs() < 1e-3, "{wo:?} {bo:?}");
                assert_eq!(
                    (
                        g.stepper_pulses,
                        g.stepper_rate_steps_per_s,
                        g.stepper_closing
                    ),
                    (
                        w.stepper_pulses,
                        w.stepper_rate_steps_per_s,
                        w.stepper_closing
                    )
                );
                assert_eq!(
                    (g.fill_valve, g.brake_high, g.e_lock, g.stepper_enable),
                    (w.fill_valve, w.brake_high, w.e_lock, w.stepper_enable)
                );
            }
        }
    }

    #[test]
    fn the_bytes_of_a_dint_land_in_the_registers_the_orders_say() {
        let mut inputs = Inputs {
            units: [UnitInputs::at_rest(0.0); UNITS],
            panel: PanelInputs::default(),
            plc: PlcState::default(),
        };
        inputs.units[0].hall_count = 0x1234_5678;
        let mut outputs = [UnitOutputs::OFF; UNITS];
        outputs[0].fill_valve = true; // bit 2 of fl's control word (register 45)
        let want = [
            // (registers 6 and 7: fl.hall), register 45
            ([0x1234, 0x5678], 0x0004),
            ([0x5678, 0x1234], 0x0004),
            ([0x3412, 0x7856], 0x0400),
            ([0x7856, 0x3412], 0x0400),
        ];
        for ((wo, bo), (hall, control)) in ORDERS.into_iter().zip(want) {
            let m = layout(wo, bo);
            let (ins, outs) = m.images();
            let mut regs = vec![0u16; ins.count as usize];
            m.encode_inputs(0, &mut regs, &inputs);
            assert_eq!(regs[6..8], hall, "{wo:?} {bo:?}: {:04x?}", &regs[6..8]);
            let mut out = vec![0u16; outs.count as usize];
            m.encode_outputs(40, &mut out, &outputs, 0);
            assert_eq!(out[45 - 40], control, "{wo:?} {bo:?}");
            // Read in the other word order, the count is another number.
            let other = match wo {
                WordOrder::HighFirst => WordOrder::LowFirst,
                WordOrder::LowFirst => WordOrder::HighFirst,
            };
            let wrong = layout(other, bo).decode_inputs(0, &regs, false);
            assert_eq!(wrong.units[0].hall_count, 0x5678_1234, "{wo:?} {bo:?}");
        }
    }
}
