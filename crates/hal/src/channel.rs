//! Channel identities, channel sets and I/O error kinds.

/// The channel table: each row a channel's doc, variant, bit, name and direction. `Channel`,
/// `Channel::ALL`, [`Channel::COUNT`], the names and the directions all follow from it;
/// [`ChannelSet`]'s width is checked against it. A new channel is one row here (and its
/// field in the frames, `crate::frames`).
macro_rules! channels {
    ($( $(#[doc = $doc:literal])* $variant:ident = $bit:literal, $name:literal, $dir:ident; )*) => {
        /// One I/O point of a unit. The discriminant is the bit used in a [`ChannelSet`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u8)]
        pub enum Channel {
            $( $(#[doc = $doc])* $variant = $bit, )*
        }

        impl Channel {
            /// How many channels a unit has.
            pub const COUNT: usize = [$($bit),*].len();

            /// Every channel, in discriminant order.
            pub const ALL: [Channel; Self::COUNT] = [$(Channel::$variant),*];

            /// True for the channels the controller writes.
            pub const fn is_output(self) -> bool {
                match self {
                    $( Channel::$variant => channels!(@output $dir), )*
                }
            }

            /// A short snake_case name.
            pub const fn name(self) -> &'static str {
                match self {
                    $( Channel::$variant => $name, )*
                }
            }
        }
    };
    (@output out) => { true };
    (@output in) => { false };
}

channels! {
    /// Stroke potentiometer, analogue in (thesis §7.3.1 pin 3).
    Pot = 0, "pot", in;
    /// Motor throttle, analogue out (pin 4).
    Throttle = 1, "throttle", out;
    /// Stepper phase-origin monitor, digital in (pin 5).
    StepperMonitor = 2, "stepper_monitor", in;
    /// Stepper alarm, digital in (pin 6).
    StepperAlarm = 3, "stepper_alarm", in;
    /// Stepper pulse train, high-speed digital out (pin 7).
    StepperPulses = 4, "stepper_pulses", out;
    /// Fill valve (valve 1), digital out (pin 8).
    FillValve = 5, "fill_valve", out;
    /// Vent valve (valve 2), digital out (pin 9).
    VentValve = 6, "vent_valve", out;
    /// Brake LOW, digital out (pin 10).
    BrakeLow = 7, "brake_low", out;
    /// Brake HIGH, digital out (pin 11).
    BrakeHigh = 8, "brake_high", out;
    /// Motor direction, digital out (pin 12).
    MotorDirection = 9, "motor_direction", out;
    /// Motor e-lock relay, digital out (pin 13).
    ELock = 10, "e_lock", out;
    /// Stepper direction, digital out (pin 14).
    StepperDirection = 11, "stepper_direction", out;
    /// Stepper activation, digital out (pin 15).
    StepperEnable = 12, "stepper_enable", out;
    /// Hall pulse counter (added, SPEC §4.1).
    Hall = 13, "hall", in;
    /// Body vertical accelerometer, analogue in (added, optional).
    Accel = 14, "accel", in;
    /// VEC200 fault LED line, digital in (added).
    MotorFaultLed = 15, "motor_fault_led", in;
}

// The bits are the discriminants: in order, from 0, without a gap.
const _: () = {
    let mut k = 0;
    while k < Channel::COUNT {
        assert!(
            Channel::ALL[k] as usize == k,
            "channel bits must be 0, 1, 2, … in order"
        );
        k += 1;
    }
    assert!(
        Channel::COUNT <= ChannelSet::CAPACITY,
        "more channels than a ChannelSet holds: widen ChannelSetBits"
    );
};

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
