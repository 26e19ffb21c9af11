//! Property tests of the runtime's command script (`sdu run --commands FILE`): any file
//! text parses or is refused with a column inside the (joined) script and a short message,
//! and a script written from actions replays them tick by tick.

use proptest::prelude::*;
use sdu_control::drive::Twist;
use sdu_runtime::commands::ScriptAction;
use sdu_runtime::{CommandScript, CommandSource, Polled};
use sdu_testkit::strings::grammar_input;
use std::time::Duration;

/// A bound on the message (assumed: the 80-character excerpt twice, the caret line and a
/// one-line message with the list of actions).
const MAX_MESSAGE_CHARS: usize = 400;

const TOKENS: &[&str] = &[
    "vx=",
    "vy=",
    "wz=",
    "start",
    "stop",
    "reset",
    "estop=",
    "commands=",
    "on",
    "off",
    "0.1s:",
    "1ms:",
    "\n",
    "#",
    "# comment\n",
];

proptest! {
    // 256 cases each (proptest's default; PROPTEST_CASES=N runs N).
    #[test]
    fn any_file_text_parses_or_names_a_column_inside_the_script(input in grammar_input(TOKENS)) {
        match CommandScript::parse(&input) {
            Ok(mut s) => {
                prop_assert!(s.end_s().is_finite() && s.end_s() >= 0.0);
                // Replaying everything at once gives finite commands.
                let p = s.poll(Duration::MAX);
                if let Some(c) = p.command {
                    prop_assert!(c.vx_m_s.is_finite() && c.vy_m_s.is_finite() && c.wz_rad_s.is_finite());
                }
            }
            Err(e) => {
                // The column is in the script the message shows (lines joined by `;`).
                let chars = e.input.chars().count();
                prop_assert!((1..=chars + 1).contains(&e.column), "column {} of {}", e.column, chars);
                prop_assert!(e.input.chars().count() <= input.chars().count() + input.lines().count());
                let n = e.to_string().chars().count();
                prop_assert!(n <= MAX_MESSAGE_CHARS, "{} characters: {}", n, e);
            }
        }
    }

    #[test]
    fn a_script_written_from_actions_replays_them(
        written in prop::collection::vec((0u32..5_000, action(), any::<bool>()), 0..12),
        newlines in any::<bool>(),
    ) {
        // As written: `N ms` or whole-second `N s` times, one item per line or `;`, with
        // comments.
        let text = written
            .iter()
            .map(|(ms, (_, a), comment)| {
                let t = if ms % 1000 == 0 { format!("{}s", ms / 1000) } else { format!("{ms}ms") };
                let c = if *comment && newlines { " # note: vx=9; 1s:stop" } else { "" };
                format!("{t}:{a}{c}")
            })
            .collect::<Vec<_>>()
            .join(if newlines { "\n" } else { "; " });
        let mut script = CommandScript::parse(&text).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // The independent replay: actions sorted by time (ties in written order), each
        // distinct time one poll.
        let mut sorted: Vec<(u32, ScriptAction)> = written.iter().map(|(ms, (a, _), _)| (*ms, *a)).collect();
        sorted.sort_by_key(|(ms, _)| *ms);
        let (mut twist, mut sending, mut estop) = (Twist::ZERO, true, false);
        let mut i = 0;
        while i < sorted.len() {
            let ms = sorted[i].0;
            let mut want = Polled::default();
            while i < sorted.len() && sorted[i].0 == ms {
                match sorted[i].1 {
                    ScriptAction::Vx(v) => twist.vx_m_s = v,
                    ScriptAction::Vy(v) => twist.vy_m_s = v,
                    ScriptAction::Wz(v) => twist.wz_rad_s = v,
                    ScriptAction::Start => want.start = true,
                    ScriptAction::Stop => want.stop = true,
                    ScriptAction::Reset => want.reset = true,
                    ScriptAction::EStop(open) => estop = open,
                    ScriptAction::Commands(on) => sending = on,
                }
                i += 1;
            }
            want.command = sending.then_some(twist);
            want.estop_open = estop;
            prop_assert_eq!(script.poll(Duration::from_millis(u64::from(ms))), want, "at {} ms of {}", ms, text);
        }
        let last_ms = sorted.last().map_or(0, |a| a.0);
        prop_assert_eq!(script.end_s(), f64::from(last_ms) * 1e-3);
    }
}

/// One action and its text.
fn action() -> impl Strategy<Value = (ScriptAction, String)> {
    let on_off = |b: bool| if b { "on" } else { "off" };
    prop_oneof![
        (-2.0f64..2.0).prop_map(|v| (ScriptAction::Vx(v), format!("vx={v}"))),
        (-2.0f64..2.0).prop_map(|v| (ScriptAction::Vy(v), format!("vy = {v:e}"))),
        (-2.0f64..2.0).prop_map(|v| (ScriptAction::Wz(v), format!("wz={v:?}"))),
        Just((ScriptAction::Start, "start".to_string())),
        Just((ScriptAction::Stop, "stop".to_string())),
        Just((ScriptAction::Reset, "reset".to_string())),
        any::<bool>().prop_map(move |b| (ScriptAction::EStop(b), format!("estop={}", on_off(b)))),
        any::<bool>()
            .prop_map(move |b| (ScriptAction::Commands(b), format!("commands={}", on_off(b)))),
    ]
}

/// Regression (the defect the twin's script properties found, in this parser too): a long
/// unknown action or value was quoted whole in the message.
#[test]
fn a_long_bad_action_is_cut_in_the_message() {
    let long = "x".repeat(5_000);
    for text in [
        format!("1s:{long}"),
        format!("1s:vx={long}"),
        format!("{long}s:start"),
    ] {
        let e = CommandScript::parse(&text).expect_err("bad");
        assert!(e.to_string().chars().count() <= MAX_MESSAGE_CHARS, "{e}");
        assert!(e.message.contains(" characters)"), "{}", e.message);
    }
}
