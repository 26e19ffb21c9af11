//! The PLC-side source that matches the map (`sdu io plc-source`): a data block in the TIA
//! Portal external-source format with one member per register of both images, and an SCL
//! function block that does what docs/io.md asks of the PLC program — the heartbeat
//! watchdog, the heartbeat echo and the pulse queue.
//!
//! Why generated: the map is configuration (`io.map.*`); a data block typed by hand drifts
//! from it one moved key at a time, and the drift shows only on the vehicle. Generated from
//! the same [`RegisterMap::points`] as `sdu io map`, a member sits at byte offset 2 × its
//! register because the block has standard (not optimized) access and every gap is filled
//! with reserved words; the tests parse the text back and check every point's offset. What
//! cannot be checked here: that TIA Portal compiles it (there is none on this machine) and
//! that the SCL behaves on a PLC — the SCL is an example to adapt (the hardware outputs and
//! the pulse-train axes are the plant's), the data block is meant to be imported as it is.

use crate::map::{Direction, Format, PlcParams, Point, RegisterMap, UNIT_NAMES, UNITS};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The data block's name (`MB_SERVER`'s `MB_HOLD_REG` points at it).
pub const DB_NAME: &str = "SDU_IO";
/// The function block's name.
pub const FB_NAME: &str = "SDU_Link";
/// How many bursts the example's pulse queue holds per unit (the HIL's PLC model: 16).
pub const QUEUE: usize = 16;

/// The two source files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlcSource {
    /// The data block (`SDU_IO.db`).
    pub db: String,
    /// The function block (`SDU_Link.scl`).
    pub scl: String,
}

/// A map the PLC source cannot express.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SourceError {
    /// Swapped bytes: an S7 stores every word big-endian.
    #[error(
        "io.map.byte_order = swapped: an S7 data block holds every word high byte first, so no data block matches a byte-swapped map (the swapped order is for couplers and gateways, which have no PLC program)"
    )]
    ByteSwapped,
}

/// One member of the data block.
#[derive(Clone, Debug, PartialEq)]
struct Member {
    name: String,
    /// `Int`, `UInt`, `Word`, `DInt`, or `Array[0..n] of Word`.
    ty: String,
    /// The register it starts at.
    register: u32,
    /// The registers it takes.
    words: u32,
    comment: String,
}

/// `fl.pot` → `fl_pot`.
fn ident(label: &str) -> String {
    label.replace('.', "_")
}

/// The name of a packed word (the map's own name for it).
fn word_name(map: &RegisterMap, register: u32) -> Option<String> {
    let vin = |off: u16| u32::from(map.inputs_start) + u32::from(off);
    if register == vin(map.vehicle_inputs.plc_status) {
        return Some("plc_status".into());
    }
    if register == vin(map.vehicle_inputs.panel) {
        return Some("panel".into());
    }
    for (u, name) in UNIT_NAMES.iter().enumerate() {
        if register == map.unit_input(u, map.unit_inputs.status) {
            return Some(format!("{name}_status"));
        }
        if register == map.unit_output(u, map.unit_outputs.control) {
            return Some(format!("{name}_control"));
        }
    }
    None
}

fn meaning(p: &Point) -> String {
    // `;` ends a point in a member's comment.
    p.meaning.replace(';', ",")
}

fn members(map: &RegisterMap) -> Vec<Member> {
    let mut by_register: BTreeMap<u32, Vec<Point>> = BTreeMap::new();
    for p in map.points() {
        by_register.entry(u32::from(p.address)).or_default().push(p);
    }
    let mut out = Vec::new();
    for (&register, pts) in &by_register {
        let dir = match pts[0].direction {
            Direction::Input => "PLC → controller",
            Direction::Output => "controller → PLC",
        };
        let at = |r: u32, words: u32| {
            if words == 2 {
                format!("registers {r}..{}, DBD{} ({dir})", r + 1, 2 * r)
            } else {
                format!("register {r}, DBW{} ({dir})", 2 * r)
            }
        };
        let p = pts[0];
        match p.format {
            Format::Bit { .. } => {
                let list: Vec<String> = pts
                    .iter()
                    .map(|q| format!("{} ({}: {})", q.label(), q.format, meaning(q)))
                    .collect();
                out.push(Member {
                    name: word_name(map, register).unwrap_or_else(|| ident(&p.label())),
                    ty: "Word".into(),
                    register,
                    words: 1,
                    comment: format!("{} — {}", list.join("; "), at(register, 1)),
                });
            }
            Format::Counter32 { word_order } => {
                let c = |w: &str| format!("{} ({w}: {}) — ", p.label(), meaning(&p));
                match word_order {
                    crate::map::WordOrder::HighFirst => out.push(Member {
                        name: ident(&p.label()),
                        ty: "DInt".into(),
                        register,
                        words: 2,
                        comment: c("DINT, high word first") + &at(register, 2),
                    }),
                    crate::map::WordOrder::LowFirst => {
                        out.push(Member {
                            name: ident(&p.label()) + "_low",
                            ty: "Word".into(),
                            register,
                            words: 1,
                            comment: c("DINT, low word: copy the counter's low word here")
                                + &at(register, 1),
                        });
                        out.push(Member {
                            name: ident(&p.label()) + "_high",
                            ty: "Word".into(),
                            register: register + 1,
                            words: 1,
                            comment: format!(
                                "high word of {} — {}",
                                p.label(),
                                at(register + 1, 1)
                            ),
                        });
                    }
                }
            }
            Format::Analog { .. }
            | Format::Unsigned { .. }
            | Format::ChannelFlags
            | Format::ChannelFlagsHigh => {
                let ty = match p.format {
                    Format::Analog { .. } => "Int",
                    Format::Unsigned { .. } => "UInt",
                    _ => "Word",
                };
                out.push(Member {
                    name: ident(&p.label()),
                    ty: ty.into(),
                    register,
                    words: 1,
                    comment: format!(
                        "{} ({}: {}) — {}",
                        p.label(),
                        p.format,
                        meaning(&p),
                        at(register, 1)
                    ),
                });
            }
        }
    }
    // Gaps (from register 0: MB_HOLD_REG points at the block's start) as reserved words.
    let mut filled = Vec::with_capacity(out.len() * 2);
    let mut next = 0u32;
    for m in out {
        if m.register > next {
            let n = m.register - next;
            filled.push(Member {
                name: format!("reserved_{next}"),
                ty: format!("Array[0..{}] of Word", n - 1),
                register: next,
                words: n,
                comment: format!("registers {next}..{} not on the map", m.register - 1),
            });
        }
        next = m.register + m.words;
        filled.push(m);
    }
    filled
}

/// The control word of the safe outputs (`UnitOutputs::IMMEDIATE_STOP`) in the map's bits.
fn safe_control(map: &RegisterMap) -> u16 {
    let (_, outs) = map.images();
    let mut regs = vec![0u16; outs.count as usize];
    map.encode_outputs(
        outs.start,
        &mut regs,
        &[crate::plc::WATCHDOG_OUTPUTS; UNITS],
        0,
    );
    let at = map.unit_output(0, map.unit_outputs.control) - u32::from(outs.start);
    regs.get(at as usize).copied().unwrap_or(0)
}

/// Generate both files for `map` (validated: the configuration loader does it) and the PLC
/// parameters `plc` (the watchdog time).
pub fn generate(map: &RegisterMap, plc: &PlcParams) -> Result<PlcSource, SourceError> {
    if map.byte_order == crate::map::ByteOrder::Swapped {
        return Err(SourceError::ByteSwapped);
    }
    let (ins, outs) = map.images();
    let mut db = String::new();
    let _ = writeln!(
        db,
        "// Generated by `sdu io plc-source` from the register map (io.map.*); do not edit: change the map and generate again.\n\
         // Import in TIA Portal: External source files > Add new external file, then Generate blocks from source.\n\
         // MB_SERVER: MB_HOLD_REG := P#DB<n>.DBX0.0 WORD {}  (holding register n = DBW 2n; the block has standard access).\n\
         // Input image (PLC → controller): registers {}..{}; output image (controller → PLC): registers {}..{}; word order {}.",
        members(map).last().map_or(0, |m| m.register + m.words),
        ins.start,
        u32::from(ins.start) + ins.count,
        outs.start,
        u32::from(outs.start) + outs.count,
        sdu_params::Choice::name(map.word_order),
    );
    let _ = writeln!(db, "DATA_BLOCK \"{DB_NAME}\"");
    db.push_str("TITLE = SDU I/O image (sdu io plc-source)\n");
    db.push_str("{ S7_Optimized_Access := 'FALSE' }\n");
    db.push_str("AUTHOR : SDU\nFAMILY : SDU\nVERSION : 0.1\nNON_RETAIN\n   STRUCT \n");
    for m in members(map) {
        let _ = writeln!(db, "      {} : {};   // {}", m.name, m.ty, m.comment);
    }
    db.push_str("   END_STRUCT;\n\n\nBEGIN\n\nEND_DATA_BLOCK\n");
    Ok(PlcSource {
        db,
        scl: scl(map, plc),
    })
}

fn scl(map: &RegisterMap, plc: &PlcParams) -> String {
    let b = &map.bits;
    let ms = (plc.watchdog_timeout_s * 1000.0).round().max(1.0) as u64;
    let last = UNITS - 1;
    let q = QUEUE - 1;
    let mut s = String::new();
    let _ = write!(
        s,
        "// Generated by `sdu io plc-source`: an EXAMPLE of what docs/io.md asks of the PLC program, on the data block \"{DB_NAME}\" (SDU_IO.db)\n\
         // Not compiled here (no TIA Portal): adapt the hardware side (analogue and digital outputs, the\n\
         // pulse-train axes) and check it on the PLC. Call it once per cycle (OB1) after copying the inputs\n\
         // into \"{DB_NAME}\" (analogue raw values, the high-speed counters, the status and diagnostics words).\n\
         FUNCTION_BLOCK \"{FB_NAME}\"\n\
         TITLE = SDU heartbeat watchdog, heartbeat echo and pulse queue\n\
         {{ S7_Optimized_Access := 'TRUE' }}\n\
         AUTHOR : SDU\n\
         VERSION : 0.1\n\
         \x20  VAR_INPUT \n\
         \x20     pto_done : Array[0..{last}] of Bool;   // the burst started by burst_start has ended (e.g. the axis's MC_MoveRelative.Done)\n\
         \x20  END_VAR\n\
         \x20  VAR_OUTPUT \n\
         \x20     tripped : Bool;   // the watchdog has tripped: every output safe (also: halt the axes, MC_Halt)\n\
         \x20     throttle : Array[0..{last}] of Int;   // raw value for each unit's throttle output (QW)\n\
         \x20     control : Array[0..{last}] of Word;   // each unit's digital outputs, bits as io.map.bits\n\
         \x20     burst_start : Array[0..{last}] of Bool;   // TRUE for one cycle: start burst_pulses at burst_rate\n\
         \x20     burst_pulses : Array[0..{last}] of UInt;\n\
         \x20     burst_rate : Array[0..{last}] of UInt;   // steps/s\n\
         \x20     burst_closing : Array[0..{last}] of Bool;   // direction: closing (firmer)\n\
         \x20  END_VAR\n\
         \x20  VAR \n\
         \x20     watchdog {{InstructionName := 'TON_TIME'; LibVersion := '1.0'}} : TON_TIME;\n\
         \x20     last_heartbeat : UInt;\n\
         \x20     seen : Bool;   // a heartbeat has changed since power-up\n\
         \x20     running : Array[0..{last}] of Bool;\n\
         \x20     q_pulses : Array[0..{last}, 0..{q}] of UInt;\n\
         \x20     q_rate : Array[0..{last}, 0..{q}] of UInt;\n\
         \x20     q_closing : Array[0..{last}, 0..{q}] of Bool;\n\
         \x20     q_head : Array[0..{last}] of Int;\n\
         \x20     q_count : Array[0..{last}] of Int;\n\
         \x20  END_VAR\n\
         \x20  VAR_TEMP \n\
         \x20     changed : Bool;\n\
         \x20     i : Int;\n\
         \x20  END_VAR\n\
         \n\
         BEGIN\n\
         \x20   REGION Heartbeat watchdog and echo (io.plc.watchdog_timeout_s = {} s)\n\
         \x20       #changed := \"{DB_NAME}\".heartbeat <> #last_heartbeat;\n\
         \x20       #last_heartbeat := \"{DB_NAME}\".heartbeat;\n\
         \x20       IF #changed THEN\n\
         \x20           #seen := TRUE;\n\
         \x20       END_IF;\n\
         \x20       // Times while the heartbeat stands; a change restarts it.\n\
         \x20       #watchdog(IN := NOT #changed, PT := T#{ms}MS);\n\
         \x20       #tripped := #watchdog.Q OR NOT #seen;\n\
         \x20       \"{DB_NAME}\".plc_status.%X{} := #tripped;\n\
         \x20       \"{DB_NAME}\".heartbeat_echo := #last_heartbeat;\n\
         \x20   END_REGION\n",
        sdu_params::Num(plc.watchdog_timeout_s),
        b.watchdog_tripped,
    );
    let safe = safe_control(map);
    for (u, name) in UNIT_NAMES.iter().enumerate() {
        let _ = write!(
            s,
            "\n\
             \x20   REGION Unit {upper}: outputs, pulse queue\n\
             \x20       IF #tripped THEN\n\
             \x20           // The safe outputs: throttle 0, brake HIGH, e-lock off, valves closed, no pulses.\n\
             \x20           #throttle[{u}] := 0;\n\
             \x20           #control[{u}] := 16#{safe:04X};\n\
             \x20           #q_count[{u}] := 0;\n\
             \x20       ELSE\n\
             \x20           #throttle[{u}] := \"{DB_NAME}\".{name}_throttle;\n\
             \x20           #control[{u}] := \"{DB_NAME}\".{name}_control;\n\
             \x20           // A new heartbeat releases this tick's burst: queue it behind the running one.\n\
             \x20           IF #changed AND \"{DB_NAME}\".{name}_pulses > 0 THEN\n\
             \x20               IF #q_count[{u}] = {QUEUE} THEN\n\
             \x20                   // Full: the oldest is lost (the controller's monitor check sees it).\n\
             \x20                   #q_head[{u}] := (#q_head[{u}] + 1) MOD {QUEUE};\n\
             \x20                   #q_count[{u}] := {q};\n\
             \x20               END_IF;\n\
             \x20               #i := (#q_head[{u}] + #q_count[{u}]) MOD {QUEUE};\n\
             \x20               #q_pulses[{u}, #i] := \"{DB_NAME}\".{name}_pulses;\n\
             \x20               #q_rate[{u}, #i] := \"{DB_NAME}\".{name}_rate;\n\
             \x20               #q_closing[{u}, #i] := \"{DB_NAME}\".{name}_control.%X{closing};\n\
             \x20               #q_count[{u}] := #q_count[{u}] + 1;\n\
             \x20           END_IF;\n\
             \x20       END_IF;\n\
             \x20       IF #running[{u}] AND (#pto_done[{u}] OR #tripped) THEN\n\
             \x20           #running[{u}] := FALSE;\n\
             \x20       END_IF;\n\
             \x20       #burst_start[{u}] := FALSE;\n\
             \x20       IF NOT #running[{u}] AND NOT #tripped AND #q_count[{u}] > 0 THEN\n\
             \x20           // Each burst in its own direction at its own rate (the axis ramps, io.plc.pulse_accel_steps_per_s2).\n\
             \x20           #burst_pulses[{u}] := #q_pulses[{u}, #q_head[{u}]];\n\
             \x20           #burst_rate[{u}] := #q_rate[{u}, #q_head[{u}]];\n\
             \x20           #burst_closing[{u}] := #q_closing[{u}, #q_head[{u}]];\n\
             \x20           #burst_start[{u}] := TRUE;\n\
             \x20           #running[{u}] := TRUE;\n\
             \x20           #q_head[{u}] := (#q_head[{u}] + 1) MOD {QUEUE};\n\
             \x20           #q_count[{u}] := #q_count[{u}] - 1;\n\
             \x20       END_IF;\n\
             \x20   END_REGION\n",
            upper = name.to_uppercase(),
            closing = b.stepper_closing,
        );
    }
    s.push_str("END_FUNCTION_BLOCK\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{ByteOrder, WordOrder};

    /// A member of a parsed data block: name, type, byte offset, comment.
    type Parsed = (String, String, u32, String);

    /// Parse the members of a data block back, computing each one's byte offset from the
    /// declarations alone (standard access: Word/Int/UInt 2 bytes, DInt 4, arrays of Word).
    fn parse(db: &str) -> Vec<Parsed> {
        let mut offset = 0;
        let mut out = Vec::new();
        let body = db
            .split_once("STRUCT")
            .and_then(|(_, r)| r.split_once("END_STRUCT"))
            .expect("a STRUCT")
            .0;
        for line in body.lines().map(str::trim).filter(|l| !l.is_empty()) {
            let (decl, comment) = line.split_once("//").unwrap_or((line, ""));
            let (name, ty) = decl.split_once(':').expect("name : type");
            let ty = ty.trim().trim_end_matches(';').trim().to_string();
            let size = match ty.as_str() {
                "Int" | "UInt" | "Word" => 2,
                "DInt" => 4,
                t => {
                    let n: u32 = t
                        .strip_prefix("Array[0..")
                        .and_then(|r| r.strip_suffix("] of Word"))
                        .and_then(|n| n.parse().ok())
                        .unwrap_or_else(|| panic!("type {t}"));
                    2 * (n + 1)
                }
            };
            out.push((
                name.trim().to_string(),
                ty,
                offset,
                comment.trim().to_string(),
            ));
            offset += size;
        }
        out
    }

    /// The point labels a member's comment names (`label (…); label (…) — where`).
    fn labels(comment: &str) -> Vec<String> {
        let points = comment.split(" — ").next().unwrap_or("");
        points
            .split("; ")
            .filter_map(|p| p.split_once(" (").map(|(l, _)| l.to_string()))
            .collect()
    }

    fn layout() -> (RegisterMap, PlcParams) {
        // The default of thesis-unit.toml (the e2e tests run on the loaded one).
        let plc = PlcParams {
            cycle_s: 0.001,
            watchdog_timeout_s: 0.05,
            pulse_accel_steps_per_s2: 20000.0,
            pulse_start_stop_rate_steps_per_s: 500.0,
        };
        (crate::map::tests::map(), plc)
    }

    fn check(map: &RegisterMap, db: &str) {
        let members = parse(db);
        for p in map.points() {
            let m = members
                .iter()
                .find(|m| labels(&m.3).contains(&p.label()))
                .unwrap_or_else(|| panic!("{} not in the data block", p.label()));
            assert_eq!(m.2, 2 * u32::from(p.address), "{}: {m:?}", p.label());
            let want = match p.format {
                Format::Analog { .. } => "Int",
                Format::Unsigned { .. } => "UInt",
                Format::Counter32 {
                    word_order: WordOrder::HighFirst,
                } => "DInt",
                _ => "Word",
            };
            assert_eq!(m.1, want, "{}", p.label());
        }
    }

    #[test]
    fn every_point_sits_at_twice_its_register_and_a_moved_map_moves_it() {
        let (map, plc) = layout();
        let src = generate(&map, &plc).expect("source");
        check(&map, &src.db);
        let members = parse(&src.db);
        let hall = members.iter().find(|m| m.0 == "fl_hall").expect("fl_hall");
        assert_eq!((hall.1.as_str(), hall.2), ("DInt", 12));
        // The gap between the images is reserved, so the output image starts at DBW80.
        let hb = members
            .iter()
            .find(|m| m.0 == "heartbeat")
            .expect("heartbeat");
        assert_eq!(hb.2, 80);
        let mut moved = map;
        moved.outputs_start = 100;
        moved.unit_inputs_stride = 9;
        moved.validate().expect("valid");
        let src2 = generate(&moved, &plc).expect("source");
        check(&moved, &src2.db);
        let hb = parse(&src2.db)
            .into_iter()
            .find(|m| m.0 == "heartbeat")
            .expect("heartbeat");
        assert_eq!(hb.2, 200);
        // Low word first: two words, the low one at the point's register.
        let mut low = map;
        low.word_order = WordOrder::LowFirst;
        let src3 = generate(&low, &plc).expect("source");
        check(&low, &src3.db);
        let p3 = parse(&src3.db);
        let lo = p3.iter().find(|m| m.0 == "fl_hall_low").expect("low");
        let hi = p3.iter().find(|m| m.0 == "fl_hall_high").expect("high");
        assert_eq!((lo.2, hi.2), (12, 14));
    }

    #[test]
    fn the_scl_uses_the_maps_bits_and_watchdog_time_and_swapped_bytes_are_refused() {
        let (mut map, mut plc) = layout();
        plc.watchdog_timeout_s = 0.08;
        map.bits.watchdog_tripped = 3;
        map.bits.stepper_closing = 8;
        map.bits.brake_high = 9;
        map.validate().expect("valid");
        let src = generate(&map, &plc).expect("source");
        assert!(src.scl.contains("PT := T#80MS"), "{}", src.scl);
        assert!(src.scl.contains("plc_status.%X3 := #tripped"));
        assert!(src.scl.contains("\"SDU_IO\".rr_control.%X8"));
        // Safe: stepper enabled (bit 1) and brake HIGH (bit 9).
        assert!(src.scl.contains("#control[2] := 16#0202;"), "{}", src.scl);
        // Every DB member the SCL names exists.
        let names: Vec<String> = parse(&src.db).into_iter().map(|m| m.0).collect();
        for part in src.scl.split("\"SDU_IO\".").skip(1) {
            let name: String = part
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            assert!(names.contains(&name), "{name} is not a member");
        }
        map.byte_order = ByteOrder::Swapped;
        assert_eq!(generate(&map, &plc), Err(SourceError::ByteSwapped));
    }
}
