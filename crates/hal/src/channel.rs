//! The channel table, and channel sets and I/O error kinds.
//!
//! Why one table: a channel used to be a row here, a field in the frames, its fail-safe
//! value in each backend and a row of the recorded message, each written by hand. Now the
//! one invocation of `channels!` below declares every per-unit channel with its frame
//! field(s), their values at rest (inputs) or when off and at an immediate stop (outputs),
//! the fail-safe value of an unreadable input, and how each field is recorded. From it
//! follow [`Channel`] (its bits, names, directions, [`Channel::ALL`]), [`UnitInputs`] and
//! [`UnitOutputs`], [`UnitInputs::REST`], [`UnitOutputs::OFF`],
//! [`UnitOutputs::IMMEDIATE_STOP`], [`UnitInputs::substitute`], and the recorded columns
//! ([`Recorded::COLUMNS`], with the `serde` feature the frames' serde form, which
//! `sdu-record` writes and its schema describes).
//!
//! A new channel: one row in the table (inputs in the order they are recorded, outputs
//! likewise; the bit is the next free one), then its register and codec in `sdu-io`, its
//! sensor or actuator in the twin (`sdu-sil`), and its user. A field recorded after
//! recordings exist carries `since N` (absent from an older file, it reads as its rest
//! value).

use crate::columns::{Cells, Column, Recorded};

/// A column list: the field's own name unless the row names its columns.
macro_rules! column_names {
    ($field:ident) => {
        &[stringify!($field)]
    };
    ($field:ident $($col:literal)+) => {
        &[$($col),+]
    };
}

/// `None`, or `Some` of the one argument.
macro_rules! some {
    () => {
        None
    };
    ($x:expr) => {
        Some($x)
    };
}

/// The channel table (module docs). Each input row: doc, `Variant = bit, "name"`, then its
/// fields: `doc name: Type = rest VALUE, fail_safe VALUE` (the fail-safe value may read
/// the last frame through the name given after `inputs`), optionally `record ["col", …]`
/// (a field recorded as several columns) and `since N`. Each output row: its fields as
/// `doc name: Type = off VALUE, stop VALUE` (the power-up value and the immediate stop's).
macro_rules! channels {
    (
        $(#[doc = $edoc:literal])*
        inputs($last:ident) {
            $(
                $(#[doc = $idoc:literal])*
                $iv:ident = $ibit:literal, $iname:literal {
                    $(
                        $(#[doc = $ifdoc:literal])*
                        $ifield:ident: $ity:ty = rest $irest:expr, fail_safe $ifs:expr
                            $(, record [$($icol:literal),+])? $(, since $isince:literal)?;
                    )+
                }
            )*
        }
        outputs {
            $(
                $(#[doc = $odoc:literal])*
                $ov:ident = $obit:literal, $oname:literal {
                    $(
                        $(#[doc = $ofdoc:literal])*
                        $ofield:ident: $oty:ty = off $ooff:expr, stop $ostop:expr
                            $(, since $osince:literal)?;
                    )+
                }
            )*
        }
    ) => {
        $(#[doc = $edoc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u8)]
        pub enum Channel {
            $( $(#[doc = $idoc])* $iv = $ibit, )*
            $( $(#[doc = $odoc])* $ov = $obit, )*
        }

        impl Channel {
            /// How many channels a unit has.
            pub const COUNT: usize = [$($ibit,)* $($obit,)*].len();

            /// Every channel, in discriminant (bit) order.
            pub const ALL: [Channel; Self::COUNT] = {
                let mut all = [$(Channel::$iv,)* $(Channel::$ov,)*];
                // The table lists inputs, then outputs: sort by bit.
                let mut i = 0;
                while i < all.len() {
                    let mut j = i + 1;
                    while j < all.len() {
                        if (all[j] as u8) < (all[i] as u8) {
                            let t = all[i];
                            all[i] = all[j];
                            all[j] = t;
                        }
                        j += 1;
                    }
                    i += 1;
                }
                all
            };

            /// True for the channels the controller writes.
            pub const fn is_output(self) -> bool {
                match self {
                    $( Channel::$iv => false, )*
                    $( Channel::$ov => true, )*
                }
            }

            /// A short snake_case name.
            pub const fn name(self) -> &'static str {
                match self {
                    $( Channel::$iv => $iname, )*
                    $( Channel::$ov => $oname, )*
                }
            }
        }

        /// Snapshot of one unit's inputs, read once per control tick (the fields follow
        /// from the channel table, `crate::channel`).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct UnitInputs {
            $( $( $(#[doc = $ifdoc])* pub $ifield: $ity, )+ )*
            /// Channels whose last read (inputs) or last write (outputs) failed.
            pub io_errors: ChannelSet,
        }

        impl UnitInputs {
            /// Every input at its rest value, no failed channel (see [`UnitInputs::at_rest`]).
            pub const REST: UnitInputs = UnitInputs {
                $( $( $ifield: $irest, )+ )*
                io_errors: ChannelSet::EMPTY,
            };

            /// Replace input channel `c`'s field(s) by the fail-safe value of a failed read
            /// and list `c` in [`UnitInputs::io_errors`]; `last` is the last frame read
            /// (a counter holds its last good count). An output channel changes nothing.
            pub fn substitute(&mut self, c: Channel, $last: &UnitInputs) {
                match c {
                    $( Channel::$iv => { $( self.$ifield = $ifs; )+ } )*
                    _ => return,
                }
                self.io_errors.insert(c);
            }
        }

        /// One unit's outputs, written once per control tick (the fields follow from the
        /// channel table, `crate::channel`).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct UnitOutputs {
            $( $( $(#[doc = $ofdoc])* pub $ofield: $oty, )+ )*
        }

        impl UnitOutputs {
            /// The immediate-stop state (SPEC §4.5): throttle 0, brake HIGH, e-lock off,
            /// valves closed, no stepper pulses (the driver stays enabled so the plunger
            /// holds its place).
            pub const IMMEDIATE_STOP: UnitOutputs = UnitOutputs {
                $( $( $ofield: $ostop, )+ )*
            };

            /// Everything off and de-energised (power-up value before the first tick).
            pub const OFF: UnitOutputs = UnitOutputs {
                $( $( $ofield: $ooff, )+ )*
            };
        }

        const INPUT_COLUMNS: usize = 0 $( $( + <$ity as Cells>::KINDS.len() )+ )* + 1;
        const OUTPUT_COLUMNS: usize = 0 $( $( + <$oty as Cells>::KINDS.len() )+ )*;

        impl Recorded for UnitInputs {
            const NAME: &'static str = "UnitInputs";
            const COLUMNS: &'static [Column] = &crate::columns::flatten::<INPUT_COLUMNS>(&[
                $( $( (
                    column_names!($ifield $($($icol)+)?),
                    <$ity as Cells>::KINDS,
                    some!($($isince)?),
                ), )+ )*
                (&["io_errors"], <ChannelSet as Cells>::KINDS, None),
            ]);
            const NAMES: &'static [&'static str] =
                &crate::columns::names::<INPUT_COLUMNS>(Self::COLUMNS);

            fn write_cells(&self, out: &mut [crate::columns::Cell]) {
                let mut i = 0;
                $( $(
                    for k in 0..<$ity as Cells>::KINDS.len() {
                        out[i] = self.$ifield.cell(k);
                        i += 1;
                    }
                )+ )*
                out[i] = self.io_errors.cell(0);
            }

            fn from_cells(
                cells: &[Option<crate::columns::Cell>],
            ) -> Result<Self, crate::columns::CellError> {
                let mut v = Self::REST;
                let mut i = 0;
                $( $(
                    for k in 0..<$ity as Cells>::KINDS.len() {
                        if let Some(c) = cells[i] {
                            v.$ifield.set_cell(k, c)?;
                        }
                        i += 1;
                    }
                )+ )*
                if let Some(c) = cells[i] {
                    v.io_errors.set_cell(0, c)?;
                }
                Ok(v)
            }
        }

        impl Recorded for UnitOutputs {
            const NAME: &'static str = "UnitOutputs";
            const COLUMNS: &'static [Column] = &crate::columns::flatten::<OUTPUT_COLUMNS>(&[
                $( $( (
                    column_names!($ofield),
                    <$oty as Cells>::KINDS,
                    some!($($osince)?),
                ), )+ )*
            ]);
            const NAMES: &'static [&'static str] =
                &crate::columns::names::<OUTPUT_COLUMNS>(Self::COLUMNS);

            fn write_cells(&self, out: &mut [crate::columns::Cell]) {
                let mut i = 0;
                $( $(
                    for k in 0..<$oty as Cells>::KINDS.len() {
                        out[i] = self.$ofield.cell(k);
                        i += 1;
                    }
                )+ )*
                let _ = i;
            }

            fn from_cells(
                cells: &[Option<crate::columns::Cell>],
            ) -> Result<Self, crate::columns::CellError> {
                let mut v = Self::OFF;
                let mut i = 0;
                $( $(
                    for k in 0..<$oty as Cells>::KINDS.len() {
                        if let Some(c) = cells[i] {
                            v.$ofield.set_cell(k, c)?;
                        }
                        i += 1;
                    }
                )+ )*
                let _ = i;
                Ok(v)
            }
        }
    };
}

channels! {
    /// One I/O point of a unit. The discriminant is the bit used in a [`ChannelSet`].
    ///
    /// ## The I/O of one unit (thesis §7.3.1, SPEC §4.1)
    ///
    /// | channel | kind | thesis pin (§7.3.1) | frame field |
    /// |---|---|---|---|
    /// | stroke pot LP-50FP, 0–10 V | analogue in | 3 | [`UnitInputs::pot_v`] |
    /// | stepper phase-origin monitor | digital in | 5 | [`UnitInputs::stepper_monitor`] |
    /// | stepper alarm | digital in | 6 | [`UnitInputs::stepper_alarm`] |
    /// | wheel speed, motor hall pulses | pulse counter | added (SPEC §4.1) | [`UnitInputs::hall_count`] |
    /// | body vertical accelerometer (optional) | analogue in | added (SPEC §4.1) | [`UnitInputs::accel_v`] |
    /// | VEC200 fault LED line | digital in | added (App. Q blink codes) | [`UnitInputs::motor_fault_led`] |
    /// | motor throttle, PLC 0–10 V (VEC200 sees 0–5 V through a ½ divider) | analogue out | 4 | [`UnitOutputs::throttle_v`] |
    /// | stepper pulse train | pulse train | 7 | [`UnitOutputs::stepper_pulses`] |
    /// | fill valve (valve 1) | digital out | 8 | [`UnitOutputs::fill_valve`] |
    /// | vent valve (valve 2) | digital out | 9 | [`UnitOutputs::vent_valve`] |
    /// | brake LOW | digital out | 10 | [`UnitOutputs::brake_low`] |
    /// | brake HIGH | digital out | 11 | [`UnitOutputs::brake_high`] |
    /// | motor direction (0 V forward, 5 V reverse) | digital out | 12 | [`UnitOutputs::motor_reverse`] |
    /// | motor e-lock (48 V relay) | digital out | 13 | [`UnitOutputs::e_lock`] |
    /// | stepper direction | digital out | 14 | [`UnitOutputs::stepper_closing`] |
    /// | stepper activation | digital out | 15 | [`UnitOutputs::stepper_enable`] |
    ///
    /// Which of the two valves fills and which vents is not stated in the thesis: valve 1 =
    /// fill is assumed. The frames carry *logical* levels ("alarm active", "valve open");
    /// electrical inversion (open-collector outputs, opto-couplers) belongs to a backend.
    inputs(last) {
        /// Stroke potentiometer, analogue in (thesis §7.3.1 pin 3).
        Pot = 0, "pot" {
            /// Stroke potentiometer LP-50FP at the PLC analogue input \[V\]; 0–10 V over 0–50 mm
            /// (thesis eq. 7.2, d\[mm\] = 5·V). `NaN` when unreadable (treated as a wire break).
            pot_v: f64 = rest 0.0, fail_safe f64::NAN;
        }
        /// Body vertical accelerometer, analogue in (added, optional).
        Accel = 14, "accel" {
            /// Body vertical accelerometer output \[V\]; `None` when no accelerometer is fitted
            /// (it is optional, SPEC §4.1). `Some(NaN)` when fitted but unreadable (laws that
            /// need it fall back).
            accel_v: Option<f64> = rest None, fail_safe Some(f64::NAN),
                record ["accel_fitted", "accel_v"];
        }
        /// Hall pulse counter (added, SPEC §4.1).
        Hall = 13, "hall" {
            /// Motor hall edge counter: cumulative, signed, wrapping \[edges\]. Unreadable: the
            /// last good count (a counter that jumps would read as wheel motion).
            hall_count: i32 = rest 0, fail_safe last.hall_count;
        }
        /// Stepper phase-origin monitor, digital in (pin 5).
        StepperMonitor = 2, "stepper_monitor" {
            /// Stepper driver phase-origin monitor output (BS1D200P10, App. O), active = at
            /// origin. Unreadable: inactive (the plunger position check may trip).
            stepper_monitor: bool = rest false, fail_safe false;
        }
        /// Stepper alarm, digital in (pin 6).
        StepperAlarm = 3, "stepper_alarm" {
            /// Stepper driver alarm output, active = alarm. Unreadable: alarm.
            stepper_alarm: bool = rest false, fail_safe true;
        }
        /// VEC200 fault LED line, digital in (added).
        MotorFaultLed = 15, "motor_fault_led" {
            /// VEC200 fault LED line, active = LED lit (App. Q Tables Q.4/Q.5 blink codes).
            /// Unreadable: lit (fail safe; the channel fault stops the vehicle).
            motor_fault_led: bool = rest false, fail_safe true;
        }
    }
    outputs {
        /// Stepper pulse train, high-speed digital out (pin 7).
        StepperPulses = 4, "stepper_pulses" {
            /// Stepper pulses to emit during the coming tick \[pulses\].
            stepper_pulses: u16 = off 0, stop 0;
            /// Pulse rate for them \[steps/s\] (0 when no pulses).
            stepper_rate_steps_per_s: f64 = off 0.0, stop 0.0;
        }
        /// Stepper direction, digital out (pin 14).
        StepperDirection = 11, "stepper_direction" {
            /// Stepper direction: `true` = plunger moves in, orifice closes (firmer).
            stepper_closing: bool = off false, stop false;
        }
        /// Stepper activation, digital out (pin 15).
        StepperEnable = 12, "stepper_enable" {
            /// Stepper driver activation (holding torque on).
            stepper_enable: bool = off false, stop true;
        }
        /// Fill valve (valve 1), digital out (pin 8).
        FillValve = 5, "fill_valve" {
            /// Fill valve open (gas in from the reservoir).
            fill_valve: bool = off false, stop false;
        }
        /// Vent valve (valve 2), digital out (pin 9).
        VentValve = 6, "vent_valve" {
            /// Vent valve open (gas out to the atmosphere).
            vent_valve: bool = off false, stop false;
        }
        /// Motor throttle, analogue out (pin 4).
        Throttle = 1, "throttle" {
            /// Throttle at the PLC analogue output \[V\], 0–10 V (the VEC200 sees half, 0–5 V).
            throttle_v: f64 = off 0.0, stop 0.0;
        }
        /// Motor direction, digital out (pin 12).
        MotorDirection = 9, "motor_direction" {
            /// Motor direction pin: `false` = forward (0 V), `true` = reverse (5 V) (thesis §7.3.1).
            motor_reverse: bool = off false, stop false;
        }
        /// Brake LOW, digital out (pin 10).
        BrakeLow = 7, "brake_low" {
            /// VEC200 brake LOW (weaker, regenerative).
            brake_low: bool = off false, stop false;
        }
        /// Brake HIGH, digital out (pin 11).
        BrakeHigh = 8, "brake_high" {
            /// VEC200 brake HIGH (stronger).
            brake_high: bool = off false, stop true;
        }
        /// Motor e-lock relay, digital out (pin 13).
        ELock = 10, "e_lock" {
            /// VEC200 e-lock: 48 V on the e-lock pin enables the controller.
            e_lock: bool = off false, stop false;
        }
    }
}

// The bits are the discriminants: every one from 0 to COUNT − 1, once.
const _: () = {
    let mut k = 0;
    while k < Channel::COUNT {
        assert!(
            Channel::ALL[k] as usize == k,
            "channel bits must be 0, 1, 2, … without a gap or a repeat"
        );
        k += 1;
    }
    assert!(
        Channel::COUNT <= ChannelSet::CAPACITY,
        "more channels than a ChannelSet holds: widen ChannelSetBits"
    );
};

impl Cells for ChannelSet {
    const KINDS: &'static [crate::columns::ColumnKind] = &[crate::columns::ColumnKind::Integer];
    fn cell(&self, k: usize) -> crate::columns::Cell {
        self.0.cell(k)
    }
    fn set_cell(
        &mut self,
        k: usize,
        c: crate::columns::Cell,
    ) -> Result<(), crate::columns::CellError> {
        self.0.set_cell(k, c)
    }
}

/// The frames' serde form: a JSON object of their columns, in order (what `sdu-record`
/// writes; `crate::columns`).
#[cfg(feature = "serde")]
macro_rules! serde_by_columns {
    ($($t:ty),*) => {$(
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                crate::columns::serde_form::serialize(self, s)
            }
        }
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                crate::columns::serde_form::deserialize(d)
            }
        }
    )*};
}
#[cfg(feature = "serde")]
serde_by_columns!(UnitInputs, UnitOutputs);

/// The integer a [`ChannelSet`] is held in (room for 32 channels; the table has
/// [`Channel::COUNT`]).
pub type ChannelSetBits = u32;

/// A set of channels (a bit mask), e.g. those whose last access failed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ChannelSet(pub ChannelSetBits);

impl ChannelSet {
    /// How many channels a set can hold.
    pub const CAPACITY: usize = ChannelSetBits::BITS as usize;

    /// The empty set.
    pub const EMPTY: ChannelSet = ChannelSet(0);

    /// True when no channel is in the set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True when `c` is in the set.
    pub const fn contains(self, c: Channel) -> bool {
        self.0 & (1 << c as ChannelSetBits) != 0
    }

    /// The set with `c` added.
    #[must_use]
    pub const fn with(self, c: Channel) -> ChannelSet {
        ChannelSet(self.0 | (1 << c as ChannelSetBits))
    }

    /// Add `c` in place.
    pub fn insert(&mut self, c: Channel) {
        *self = self.with(c);
    }

    /// The union of two sets.
    #[must_use]
    pub const fn union(self, other: ChannelSet) -> ChannelSet {
        ChannelSet(self.0 | other.0)
    }

    /// True when any output channel is in the set.
    pub fn any_output(self) -> bool {
        Channel::ALL
            .iter()
            .any(|&c| c.is_output() && self.contains(c))
    }

    /// Iterate over the channels in the set.
    pub fn iter(self) -> impl Iterator<Item = Channel> {
        Channel::ALL.into_iter().filter(move |&c| self.contains(c))
    }
}

/// Why one channel access failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IoErrorKind {
    /// The channel (module, wire, bus node) does not answer.
    NotResponding,
    /// The value cannot be represented by the channel (e.g. an analogue output outside its range).
    OutOfRange,
    /// The channel is busy (e.g. a pulse train still emitting the previous burst).
    Busy,
    /// Any other backend-specific failure.
    Other,
}
