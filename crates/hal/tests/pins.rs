//! `UnitPins` maps channels to frames, substitutes fail-safe values for failed reads and
//! reports every failed channel.

use std::cell::RefCell;
use std::rc::Rc;

use sdu_hal::{
    AnalogIn, AnalogOut, Channel, ChannelSet, DigitalIn, DigitalOut, IoErrorKind, PulseCounter,
    PulseTrain, UnitInputs, UnitIo, UnitOutputs, UnitPins,
};

/// A shared cell standing in for a wire: the test sets or reads it, the pin reads or sets it.
#[derive(Clone, Default)]
struct Wire<T: Copy + Default>(Rc<RefCell<Option<T>>>);

impl<T: Copy + Default> Wire<T> {
    fn ok(v: T) -> Self {
        Self(Rc::new(RefCell::new(Some(v))))
    }
    fn broken() -> Self {
        Self(Rc::new(RefCell::new(None)))
    }
    fn get(&self) -> Result<T, IoErrorKind> {
        self.0.borrow().ok_or(IoErrorKind::NotResponding)
    }
    fn put(&self, v: T) -> Result<(), IoErrorKind> {
        let mut slot = self.0.borrow_mut();
        match *slot {
            Some(_) => {
                *slot = Some(v);
                Ok(())
            }
            None => Err(IoErrorKind::NotResponding),
        }
    }
}

impl AnalogIn for Wire<f64> {
    fn read_v(&mut self) -> Result<f64, IoErrorKind> {
        self.get()
    }
}
impl AnalogOut for Wire<f64> {
    fn write_v(&mut self, v: f64) -> Result<(), IoErrorKind> {
        if !(0.0..=10.0).contains(&v) {
            return Err(IoErrorKind::OutOfRange);
        }
        self.put(v)
    }
}
impl DigitalIn for Wire<bool> {
    fn is_active(&mut self) -> Result<bool, IoErrorKind> {
        self.get()
    }
}
impl DigitalOut for Wire<bool> {
    fn set_active(&mut self, a: bool) -> Result<(), IoErrorKind> {
        self.put(a)
    }
}
impl PulseCounter for Wire<i32> {
    fn count(&mut self) -> Result<i32, IoErrorKind> {
        self.get()
    }
}
impl PulseTrain for Wire<(u16, f64)> {
    fn emit(&mut self, p: u16, r: f64) -> Result<(), IoErrorKind> {
        self.put((p, r))
    }
}

type Pins = UnitPins<Wire<f64>, Wire<f64>, Wire<bool>, Wire<bool>, Wire<(u16, f64)>, Wire<i32>>;

struct Rig {
    pins: Pins,
    pot: Wire<f64>,
    throttle: Wire<f64>,
    di: [Wire<bool>; 3],
    hall: Wire<i32>,
    pulses: Wire<(u16, f64)>,
    dout: [Wire<bool>; 8],
}

fn rig(accel: Option<Wire<f64>>) -> Rig {
    let pot = Wire::ok(5.0);
    let throttle = Wire::ok(0.0);
    let di = [Wire::ok(true), Wire::ok(false), Wire::ok(true)];
    let hall = Wire::ok(1234);
    let pulses = Wire::ok((0, 0.0));
    let dout: [Wire<bool>; 8] = core::array::from_fn(|_| Wire::ok(false));
    let pins = UnitPins::new(
        pot.clone(),
        accel,
        throttle.clone(),
        di.clone(),
        hall.clone(),
        pulses.clone(),
        dout.clone(),
    );
    Rig {
        pins,
        pot,
        throttle,
        di,
        hall,
        pulses,
        dout,
    }
}

#[test]
fn healthy_channels_map_to_the_frame() {
    let mut r = rig(Some(Wire::ok(5.2)));
    let i = r.pins.read_inputs();
    assert_eq!(
        i,
        UnitInputs {
            pot_v: 5.0,
            accel_v: Some(5.2),
            stepper_monitor: true,
            stepper_alarm: false,
            hall_count: 1234,
            motor_fault_led: true,
            ..UnitInputs::REST
        }
    );
    let o = UnitOutputs {
        stepper_pulses: 2,
        stepper_rate_steps_per_s: 2000.0,
        stepper_closing: true,
        stepper_enable: true,
        fill_valve: true,
        throttle_v: 7.5,
        motor_reverse: true,
        brake_high: true,
        e_lock: true,
        ..UnitOutputs::OFF
    };
    assert_eq!(r.pins.write_outputs(&o), Ok(()));
    assert_eq!(r.throttle.get(), Ok(7.5));
    assert_eq!(r.pulses.get(), Ok((2, 2000.0)));
    // [stepper_direction, stepper_enable, fill, vent, motor_direction, brake_low, brake_high, e_lock]
    let expect = [true, true, true, false, true, false, true, true];
    for (w, e) in r.dout.iter().zip(expect) {
        assert_eq!(w.get(), Ok(e));
    }
    // Unused wires are untouched.
    assert_eq!(r.pot.get(), Ok(5.0));
    assert_eq!(r.di[0].get(), Ok(true));
    assert_eq!(r.hall.get(), Ok(1234));
}

#[test]
fn failed_reads_give_fail_safe_values_and_are_reported() {
    let mut r = rig(Some(Wire::broken()));
    // A good read first, so the hall counter has a last good value.
    let _ = r.pins.read_inputs();
    *r.pot.0.borrow_mut() = None;
    *r.di[1].0.borrow_mut() = None; // alarm
    *r.hall.0.borrow_mut() = None;
    let i = r.pins.read_inputs();
    assert!(i.pot_v.is_nan(), "pot unreadable reads as NaN (wire break)");
    assert!(matches!(i.accel_v, Some(v) if v.is_nan()));
    assert!(i.stepper_alarm, "an unreadable alarm line reads as alarm");
    assert_eq!(i.hall_count, 1234, "the last good count is held");
    for c in [
        Channel::Pot,
        Channel::Accel,
        Channel::StepperAlarm,
        Channel::Hall,
    ] {
        assert!(i.io_errors.contains(c), "{c:?} reported");
    }
    assert!(!i.io_errors.contains(Channel::StepperMonitor));
    assert!(!i.io_errors.any_output());
}

#[test]
fn failed_writes_are_returned_reported_and_do_not_stop_the_other_channels() {
    let mut r = rig(None);
    *r.dout[7].0.borrow_mut() = None; // e-lock relay broken
    let o = UnitOutputs {
        throttle_v: 12.0, // out of the 0-10 V range: rejected by the channel
        fill_valve: true,
        ..UnitOutputs::IMMEDIATE_STOP
    };
    let failed = r.pins.write_outputs(&o).expect_err("two channels fail");
    assert!(failed.contains(Channel::ELock) && failed.contains(Channel::Throttle));
    assert_eq!(failed.iter().count(), 2);
    // Channels after the failing ones were still written.
    assert_eq!(r.dout[2].get(), Ok(true), "fill valve written");
    assert_eq!(r.dout[6].get(), Ok(true), "brake HIGH written");
    // The failure is reported with the next input frame, then cleared by a good write.
    let i = r.pins.read_inputs();
    assert!(i.io_errors.contains(Channel::ELock) && i.io_errors.any_output());
    assert_eq!(i.accel_v, None, "no accelerometer fitted");
    *r.dout[7].0.borrow_mut() = Some(false);
    assert_eq!(r.pins.write_outputs(&UnitOutputs::IMMEDIATE_STOP), Ok(()));
    assert!(r.pins.read_inputs().io_errors.is_empty());
}

#[test]
fn channel_set_operations() {
    let s = ChannelSet::EMPTY.with(Channel::Pot).with(Channel::ELock);
    assert!(s.contains(Channel::Pot) && s.contains(Channel::ELock));
    assert!(!s.contains(Channel::Hall));
    assert!(s.any_output());
    assert!(!ChannelSet::EMPTY.with(Channel::Pot).any_output());
    let names: Vec<&str> = s.iter().map(Channel::name).collect();
    assert_eq!(names, ["pot", "e_lock"]);
    // Every channel has its own bit.
    let all = Channel::ALL
        .iter()
        .fold(ChannelSet::EMPTY, |acc, &c| acc.with(c));
    assert_eq!(all.0.count_ones() as usize, Channel::COUNT);
    assert_eq!(all.0, (1 << Channel::COUNT) - 1, "bits 0 .. COUNT, no gap");
    // The names are the table's, each once.
    let mut names: Vec<&str> = Channel::ALL.iter().map(|c| c.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), Channel::COUNT);
    assert_eq!(Channel::ALL.iter().filter(|c| c.is_output()).count(), 10);
}
