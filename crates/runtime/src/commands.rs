//! Where the navigation's commands and the operator's buttons come from, besides the PLC's
//! panel word: a timed command script (`--commands FILE`) and a loopback UDP endpoint
//! taking JSON twists. Each is polled once per tick; nothing blocks.
//!
//! ## Command script grammar (the timed-script grammar of `sdu-script`, like `--actuate`)
//! ```text
//! script := item (';' item)*            newlines count as ';', '#' starts a comment
//! item   := TIME ':' action (',' action)*
//! action := 'vx=' M_S | 'vy=' M_S | 'wz=' RAD_S     the twist from now on (REP 103: x
//!                                                    forward, y left, z up)
//!         | 'start' | 'stop' | 'reset'               a button press (one tick)
//!         | 'estop=' ('on'|'off')                    open / close the e-stop chain
//!         | 'commands=' ('on'|'off')                 stop / resume sending (the controller's
//!                                                    command timeout then applies)
//! ```
//! Example: `0s:vx=0; 0.1s:start; 1s:vx=0.5; 6s:vx=0; 8s:stop`. The script's twist is sent
//! every tick while sending is on. `sdu run` reads it with the controller's limits
//! ([`CommandScript::parse_within`]): a speed above `control.limits.max_speed_m_s` or a yaw
//! rate above `max_yaw_rate_rad_s` is refused (the controller would clamp it without a
//! word), and so is one axis or button given twice at one instant.
//!
//! ## UDP
//! One JSON object per datagram, on a loopback address by default:
//! `{"vx_m_s": 0.5, "vy_m_s": 0.0, "wz_rad_s": 0.1}` (missing fields are 0), optionally with
//! `"start": true`, `"stop": true`, `"reset": true`. Each valid datagram is one command; the
//! controller's command timeout (`control.command_timeout_s`) stops the vehicle when they
//! stop coming. A datagram that is not such an object is counted and dropped.

use sdu_control::drive::Twist;
use sdu_script::{ScriptError, on_off, token};
use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

/// What the command sources give for one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Polled {
    /// A command received this tick.
    pub command: Option<Twist>,
    /// Start pressed.
    pub start: bool,
    /// Stop pressed.
    pub stop: bool,
    /// Reset pressed.
    pub reset: bool,
    /// The e-stop chain open (from the script).
    pub estop_open: bool,
}

/// A source of commands, polled once per tick.
pub trait CommandSource {
    /// What arrived by `t` (the run's time since its start).
    fn poll(&mut self, t: Duration) -> Polled;
}

/// One scripted action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScriptAction {
    /// Forward speed from now on \[m/s\].
    Vx(f64),
    /// Leftward speed \[m/s\].
    Vy(f64),
    /// Yaw rate \[rad/s\].
    Wz(f64),
    /// Press start.
    Start,
    /// Press stop.
    Stop,
    /// Press reset.
    Reset,
    /// Open (`true`) or close the e-stop chain.
    EStop(bool),
    /// Send commands (`true`) or stop sending.
    Commands(bool),
}

/// A timed command script.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CommandScript {
    actions: Vec<(f64, ScriptAction)>,
    next: usize,
    twist: Twist,
    sending: bool,
    estop_open: bool,
}

const WHAT: &str = "command script";

impl CommandScript {
    /// Parse a script (see the module docs). Lines are items (`;` also separates them);
    /// `#` starts a comment to the end of its line. Any finite speed is taken; see
    /// [`Self::parse_within`] for the controller's limits.
    pub fn parse(text: &str) -> Result<Self, ScriptError> {
        Self::parse_within(text, None)
    }

    /// [`Self::parse`], refusing what the controller would not do as written: with
    /// `limits`, a speed above `max_speed_m_s` or a yaw rate above `max_yaw_rate_rad_s` (the
    /// controller would clamp it without a word), naming the limit's key; and always one
    /// axis (or one button) given twice at the same instant (the last would win).
    pub fn parse_within(
        text: &str,
        limits: Option<&sdu_control::drive::TwistLimits>,
    ) -> Result<Self, ScriptError> {
        let joined: String = text
            .lines()
            .map(|l| l.split_once('#').map_or(l, |(a, _)| a))
            .collect::<Vec<_>>()
            .join(";");
        let mut actions = Vec::new();
        // Every (instant, action) so far: one value per axis (or button) and instant, also
        // across items that name the same instant.
        let mut given: std::collections::HashSet<(u64, String)> = Default::default();
        for (t, _, acts) in sdu_script::items(WHAT, &joined, "0.1s:start")? {
            for a in acts {
                if !given.insert((t.to_bits(), a.key.to_string())) {
                    return Err(ScriptError::at(
                        WHAT,
                        &joined,
                        a.at,
                        format!(
                            "`{}` is given twice at {t} s: one value per axis and instant",
                            token(a.key),
                        ),
                    ));
                }
                // The limit of an axis: its key and the largest magnitude the controller takes.
                let bound = |key: &str| -> Option<(&'static str, f64, &'static str)> {
                    let l = limits?;
                    match key {
                        "vx" | "vy" => {
                            Some(("control.limits.max_speed_m_s", l.max_speed_m_s, "m/s"))
                        }
                        "wz" => Some((
                            "control.limits.max_yaw_rate_rad_s",
                            l.max_yaw_rate_rad_s,
                            "rad/s",
                        )),
                        _ => None,
                    }
                };
                let num = |v: Option<(usize, &str)>| -> Result<f64, ScriptError> {
                    let (at, s) = v.ok_or_else(|| {
                        ScriptError::at(WHAT, &joined, a.at, format!("`{}` needs =VALUE", a.key))
                    })?;
                    let x = s
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| {
                            ScriptError::at(
                                WHAT,
                                &joined,
                                at,
                                format!("`{}` is not a number", token(s)),
                            )
                        })?;
                    if let Some((key, max, unit)) = bound(a.key)
                        && x.abs() > max
                    {
                        return Err(ScriptError::at(
                            WHAT,
                            &joined,
                            at,
                            format!(
                                "`{}={}` is beyond the controller's limit of ±{max} {unit} (`{key}`); allowed: -{max} ..= {max}",
                                a.key,
                                token(s),
                            ),
                        ));
                    }
                    Ok(x)
                };
                let flag = |v: Option<(usize, &str)>| -> Result<bool, ScriptError> {
                    let (at, s) = v.ok_or_else(|| {
                        ScriptError::at(
                            WHAT,
                            &joined,
                            a.at,
                            format!("`{}` needs =on or =off", a.key),
                        )
                    })?;
                    on_off(WHAT, &joined, at, s)
                };
                let bare = |act: ScriptAction| -> Result<ScriptAction, ScriptError> {
                    match a.value {
                        None => Ok(act),
                        Some((at, _)) => Err(ScriptError::at(
                            WHAT,
                            &joined,
                            at,
                            format!("`{}` takes no value", a.key),
                        )),
                    }
                };
                let act = match a.key {
                    "vx" => ScriptAction::Vx(num(a.value)?),
                    "vy" => ScriptAction::Vy(num(a.value)?),
                    "wz" => ScriptAction::Wz(num(a.value)?),
                    "start" => bare(ScriptAction::Start)?,
                    "stop" => bare(ScriptAction::Stop)?,
                    "reset" => bare(ScriptAction::Reset)?,
                    "estop" => ScriptAction::EStop(flag(a.value)?),
                    "commands" => ScriptAction::Commands(flag(a.value)?),
                    other => {
                        return Err(ScriptError::at(
                            WHAT,
                            &joined,
                            a.at,
                            format!(
                                "unknown action `{}`; allowed: vx=, vy=, wz=, start, stop, reset, estop=on|off, commands=on|off",
                                token(other)
                            ),
                        ));
                    }
                };
                actions.push((t, act));
            }
        }
        actions.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(Self {
            actions,
            next: 0,
            twist: Twist::ZERO,
            sending: true,
            estop_open: false,
        })
    }

    /// The time of the last action \[s\].
    pub fn end_s(&self) -> f64 {
        self.actions.last().map_or(0.0, |a| a.0)
    }
}

impl CommandSource for CommandScript {
    fn poll(&mut self, t: Duration) -> Polled {
        let mut p = Polled::default();
        let now = t.as_secs_f64();
        while let Some(&(at, a)) = self.actions.get(self.next) {
            // Half a microsecond of slack: a script time that is a whole tick is due on it.
            if at > now + 5e-7 {
                break;
            }
            self.next += 1;
            match a {
                ScriptAction::Vx(v) => self.twist.vx_m_s = v,
                ScriptAction::Vy(v) => self.twist.vy_m_s = v,
                ScriptAction::Wz(v) => self.twist.wz_rad_s = v,
                ScriptAction::Start => p.start = true,
                ScriptAction::Stop => p.stop = true,
                ScriptAction::Reset => p.reset = true,
                ScriptAction::EStop(open) => self.estop_open = open,
                ScriptAction::Commands(on) => self.sending = on,
            }
        }
        p.command = self.sending.then_some(self.twist);
        p.estop_open = self.estop_open;
        p
    }
}

/// The JSON of one UDP command.
#[derive(Clone, Copy, Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct UdpCommand {
    #[serde(default)]
    vx_m_s: f64,
    #[serde(default)]
    vy_m_s: f64,
    #[serde(default)]
    wz_rad_s: f64,
    #[serde(default)]
    start: bool,
    #[serde(default)]
    stop: bool,
    #[serde(default)]
    reset: bool,
}

/// Commands as JSON datagrams on a UDP socket (non-blocking).
#[derive(Debug)]
pub struct UdpCommands {
    socket: UdpSocket,
    buf: Box<[u8; 2048]>,
    /// Datagrams dropped as not a command.
    pub rejected: u64,
    /// Commands taken.
    pub accepted: u64,
}

impl UdpCommands {
    /// Bind `addr` (a non-loopback address must be asked for by the caller explicitly).
    pub fn bind(addr: SocketAddr) -> std::io::Result<Self> {
        let socket = UdpSocket::bind(addr)?;
        socket.set_nonblocking(true)?;
        Ok(Self {
            socket,
            buf: Box::new([0; 2048]),
            rejected: 0,
            accepted: 0,
        })
    }

    /// The address bound.
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.socket.local_addr()
    }
}

impl CommandSource for UdpCommands {
    fn poll(&mut self, _t: Duration) -> Polled {
        let mut p = Polled::default();
        // Everything that arrived since the last tick; the last command wins, buttons add up.
        while let Ok(n) = self.socket.recv(&mut self.buf[..]) {
            match serde_json::from_slice::<UdpCommand>(&self.buf[..n]) {
                Ok(c) => {
                    self.accepted += 1;
                    p.command = Some(Twist {
                        vx_m_s: c.vx_m_s,
                        vy_m_s: c.vy_m_s,
                        wz_rad_s: c.wz_rad_s,
                    });
                    p.start |= c.start;
                    p.stop |= c.stop;
                    p.reset |= c.reset;
                }
                Err(_) => self.rejected += 1,
            }
        }
        p
    }
}

/// Several sources as one: the last command of the tick wins (in the order given), buttons
/// and the e-stop add up. None at all: no command ever (the vehicle stands).
#[derive(Default)]
pub struct AllOf<'a>(pub Vec<&'a mut dyn CommandSource>);

impl CommandSource for AllOf<'_> {
    fn poll(&mut self, t: Duration) -> Polled {
        let mut out = Polled::default();
        for s in self.0.iter_mut() {
            let p = s.poll(t);
            out.command = p.command.or(out.command);
            out.start |= p.start;
            out.stop |= p.stop;
            out.reset |= p.reset;
            out.estop_open |= p.estop_open;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: f64) -> Duration {
        Duration::from_secs_f64(s)
    }

    #[test]
    fn speeds_beyond_the_controllers_limits_and_an_axis_given_twice_are_refused() {
        let limits = sdu_control::drive::TwistLimits::THESIS;
        let within = |t: &str| CommandScript::parse_within(t, Some(&limits));
        // At the limit: taken.
        within(&format!(
            "1s:vx={}, vy=-{}",
            limits.max_speed_m_s, limits.max_speed_m_s
        ))
        .expect("at the limit");
        within(&format!("1s:wz={}", limits.max_yaw_rate_rad_s)).expect("at the limit");
        // Beyond it: refused, naming the key and the allowed span, at the value's column.
        let e = within("1s:vx=1e308").expect_err("beyond");
        assert!(
            e.message.contains("control.limits.max_speed_m_s")
                && e.message.contains("allowed: -1.3 ..= 1.3"),
            "{e}"
        );
        assert_eq!(e.column, 7, "{e}");
        let e = within("0s:vy=-1.31").expect_err("beyond");
        assert!(e.message.contains("max_speed_m_s"), "{e}");
        let e = within("0s:wz=1e9").expect_err("beyond");
        assert!(
            e.message.contains("control.limits.max_yaw_rate_rad_s"),
            "{e}"
        );
        // Without limits any finite speed is taken (the UDP path and the old callers).
        CommandScript::parse("1s:vx=1e308").expect("no limits");
        // One axis twice at one instant: refused, with or without limits.
        for e in [
            CommandScript::parse("1s:vx=0.2, vx=0.3").expect_err("twice"),
            within("1s:start, start").expect_err("twice"),
        ] {
            assert!(e.message.contains("given twice at 1 s"), "{e}");
        }
        // The same axis at two instants, or two axes at one: fine.
        within("1s:vx=0.2; 2s:vx=0.3; 2s:vy=0.1").expect("distinct");
        // Across items naming the same instant, too.
        let e = within("2s:vx=0.3; 2s:vx=0.1").expect_err("twice");
        assert!(e.message.contains("given twice at 2 s"), "{e}");
    }

    #[test]
    fn a_script_sends_its_twist_every_tick_and_presses_buttons_once() {
        let mut s = CommandScript::parse(
            "# drive forward for five seconds\n0s:vx=0\n0.1s:start\n1s:vx=0.5, wz=0.1; 6s:vx=0\n7s:commands=off; 8s:estop=on",
        )
        .expect("valid");
        assert_eq!(s.end_s(), 8.0);
        let p = s.poll(at(0.0));
        assert_eq!(p.command, Some(Twist::ZERO));
        assert!(!p.start);
        assert!(s.poll(at(0.1)).start);
        assert!(!s.poll(at(0.101)).start, "a press lasts one tick");
        let p = s.poll(at(1.0));
        assert_eq!(p.command.map(|c| (c.vx_m_s, c.wz_rad_s)), Some((0.5, 0.1)));
        assert_eq!(s.poll(at(6.5)).command.map(|c| c.vx_m_s), Some(0.0));
        assert_eq!(s.poll(at(7.0)).command, None, "sending stopped");
        assert!(s.poll(at(8.0)).estop_open);
    }

    #[test]
    fn a_bad_script_names_the_column() {
        let e = CommandScript::parse("1s:vx=fast").expect_err("not a number");
        assert_eq!(e.column, 7, "{e}");
        let e = CommandScript::parse("1s:jump").expect_err("unknown");
        assert!(e.message.contains("allowed: vx="), "{e}");
        let e = CommandScript::parse("1s:start=on").expect_err("no value");
        assert!(e.message.contains("takes no value"), "{e}");
        let e = CommandScript::parse("1s:estop").expect_err("needs on/off");
        assert!(e.message.contains("=on or =off"), "{e}");
    }

    #[test]
    fn udp_json_twists_and_junk() {
        let mut u = UdpCommands::bind("127.0.0.1:0".parse().expect("addr")).expect("bind");
        let to = u.local_addr().expect("addr");
        let tx = UdpSocket::bind("127.0.0.1:0").expect("bind");
        tx.send_to(br#"{"vx_m_s": 0.4}"#, to).expect("send");
        tx.send_to(b"not json", to).expect("send");
        tx.send_to(br#"{"vx_m_s": 0.2, "start": true}"#, to)
            .expect("send");
        tx.send_to(br#"{"speed": 1}"#, to).expect("send");
        // Loopback delivery is immediate but not synchronous with send_to: poll until both
        // commands have arrived.
        let mut p = Polled::default();
        let mut starts = false;
        for _ in 0..100 {
            let q = u.poll(Duration::ZERO);
            p.command = q.command.or(p.command);
            starts |= q.start;
            if u.accepted + u.rejected == 4 {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        assert_eq!((u.accepted, u.rejected), (2, 2));
        assert_eq!(p.command.map(|c| c.vx_m_s), Some(0.2), "the last one wins");
        assert!(starts);
        assert_eq!(u.poll(Duration::ZERO), Polled::default(), "nothing new");
    }
}
