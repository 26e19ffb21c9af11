//! The thesis's claims against our findings: the seven objectives of thesis §2.4 (claimed
//! fulfilled in §9.2), each paired with the SIL criteria tagged with its number
//! (`Criterion::objective`) or with why software cannot check it, and the design tools'
//! rating checks of the parts the thesis chose.

use sdu_design::Status;
use sdu_report::{Block, Cell, Section, Table};
use sdu_sil::campaign::Ran;
use sdu_sil::scenario::{Criterion, num};

/// A thesis objective (its evidence: every scenario criterion tagged with its number,
/// `Criterion::objective`), or why software cannot check it.
pub struct Claim {
    /// Its number in §2.4 (the criteria's `objective` tag).
    pub number: u8,
    /// The objective as the thesis states it, with its number and sections.
    pub objective: &'static str,
    /// Why software cannot check it; empty when the SIL criteria measure it.
    pub unchecked_why: &'static str,
}

/// The seven objectives of thesis §2.4 (claimed fulfilled in §9.2).
pub const CLAIMS: [Claim; 7] = [
    Claim {
        number: 1,
        objective: "1. The AGV weighs up to 1000 kg: each of the four units handles 250 kg (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 2,
        objective: "2. The drive unit is modular and detachable (§2.4, §9.2)",
        unchecked_why: "mechanical design: not checkable in software",
    },
    Claim {
        number: 3,
        objective: "3. Fully loaded, the suspension handles a 10 mm deviation of the driving plane with all wheels in contact (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 4,
        objective: "4. The maximum speed of the drive train is 1.3 m/s (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 5,
        objective: "5. The system is safe to use in a factory (§2.4, §9.2)",
        unchecked_why: "",
    },
    Claim {
        number: 6,
        objective: "6. A unit can be removed from the AGV in under 5 min (§2.4, §9.2)",
        unchecked_why: "a handling time: not checkable in software",
    },
    Claim {
        number: 7,
        objective: "7. The unit runs off the 24 V DC and 48 V DC on the AGV (§2.4, §9.2)",
        unchecked_why: "electrical supply: not simulated (the twin's motor runs at 48 V)",
    },
];

fn criterion_clause(c: &Criterion) -> String {
    let unit = match c.unit.as_str() {
        "" | "-" => String::new(),
        u => format!(" {u}"),
    };
    format!(
        "{}{}: {}{unit} (needs {}{unit})",
        if c.pass { "" } else { "FAIL " },
        c.name,
        num(c.value),
        c.bound_text(),
    )
}

/// The finding and the verdict cell of one claim, from the measured criteria.
pub fn claim_row(claim: &Claim, ran: &[Ran]) -> (String, Cell) {
    if !claim.unchecked_why.is_empty() {
        return (claim.unchecked_why.to_string(), Cell::text("not checked"));
    }
    let mut parts = Vec::new();
    let mut all_pass = true;
    let mut not_run = false;
    let mut any = false;
    for r in ran {
        match &r.result {
            Ok(o) => {
                let cs: Vec<&Criterion> = o
                    .criteria
                    .iter()
                    .filter(|c| c.objective == Some(claim.number))
                    .collect();
                if cs.is_empty() {
                    continue;
                }
                any = true;
                let held = cs.iter().filter(|c| c.pass).count();
                all_pass &= held == cs.len();
                let mut clauses: Vec<String> = cs
                    .iter()
                    .filter(|c| !c.pass)
                    .map(|c| criterion_clause(c))
                    .collect();
                clauses.extend(cs.iter().filter(|c| c.pass).map(|c| criterion_clause(c)));
                parts.push(format!(
                    "{} ({held}/{} hold): {}",
                    r.name.name(),
                    cs.len(),
                    clauses.join("; ")
                ));
            }
            Err(e) => {
                not_run = true;
                parts.push(format!("{}: could not run ({e})", r.name.name()));
            }
        }
    }
    let cell = if not_run {
        Cell::text("NOT RUN")
    } else if !any {
        parts.push("no scenario measures it in this run".to_string());
        Cell::text("not checked")
    } else {
        Cell::pass(all_pass)
    };
    (parts.join(" | "), cell)
}

/// The `claims` section: the seven objectives, then the design tools' rating checks (one
/// FAIL row when the design tools could not be computed: `design` is `None`).
pub fn section(ran: &[Ran], design: Option<&[sdu_design::Report]>) -> Section {
    let mut rows: Vec<Vec<Cell>> = CLAIMS
        .iter()
        .map(|c| {
            let (finding, verdict) = claim_row(c, ran);
            vec![Cell::text(c.objective), Cell::text(finding), verdict]
        })
        .collect();
    if design.is_none() {
        rows.push(vec![
            Cell::text("The chosen parts are rated for their demands"),
            Cell::text("not checked: the design tools could not be computed (see Design tools)"),
            Cell::pass(false),
        ]);
    }
    for c in sdu_design::rating_checks(design.unwrap_or_default()) {
        rows.push(vec![
            Cell::text(format!(
                "The chosen part is rated for its demand: {} ({})",
                c.label, c.reference
            )),
            Cell::text(format!(
                "{}: demand {} {u}, capacity {} {u}, margin {}{}",
                c.basis_text(),
                c.demand_text(),
                c.capacity_text(),
                c.margin_text(),
                c.note.as_ref().map_or(String::new(), |n| format!(" — {n}")),
                u = c.unit
            )),
            Cell::pass(c.status == Status::Pass),
        ]);
    }
    Section::new("claims", "Thesis claims against our findings")
        .with_block(Block::Paragraph(
            "The thesis lists seven objectives (§2.4) and reports all of them fulfilled (§9.2). \
             Each row pairs an objective with the SIL criteria that measure it in this run \
             (failures first); the rows after the seventh are the design tools' rating checks \
             of the parts the thesis chose."
                .into(),
        ))
        .with_block(Block::Table(Table {
            caption: "Thesis claims — our findings — verdict".into(),
            headers: vec![
                "thesis claim".into(),
                "our finding".into(),
                "verdict".into(),
            ],
            rows,
        }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdu_sil::scenario::ScenarioName;

    #[test]
    fn a_claim_whose_scenario_could_not_run_is_not_run_and_says_why() {
        let ran = vec![Ran {
            name: ScenarioName::Faults,
            result: Err(sdu_sil::SilError::Setup("WIP".into())),
        }];
        let (finding, cell) = claim_row(&CLAIMS[4], &ran);
        assert_eq!(finding, "faults: could not run (setup: WIP)");
        assert_eq!(cell.text, "NOT RUN");
        let (finding, cell) = claim_row(&CLAIMS[1], &ran);
        assert!(finding.contains("not checkable"));
        assert_eq!(cell.text, "not checked");
        let (finding, cell) = claim_row(&CLAIMS[3], &[]);
        assert_eq!(finding, "no scenario measures it in this run");
        assert_eq!(cell.text, "not checked");
    }

    #[test]
    fn a_claim_takes_exactly_the_criteria_tagged_with_its_objective() {
        use sdu_sil::scenario::{Relation, SourceKind};
        let tagged = Criterion::new(
            "a wheel keeps contact",
            Relation::Above,
            0.0,
            -1.0,
            "N",
            SourceKind::ThesisObjective,
            "s",
        )
        .because("lifted")
        .objective(3);
        let other = Criterion::new(
            "comfort",
            Relation::AtMost,
            1.0,
            9.0,
            "m/s²",
            SourceKind::Assumed,
            "s",
        );
        let outcome = sdu_sil::ScenarioOutcome {
            scenario: "twist".into(),
            mode: "reduced",
            pass: false,
            criteria: vec![tagged, other],
            metrics: Default::default(),
            notes: vec![],
            simulated_s: 1.0,
            wall_s: 1.0,
            real_time_factor: 1.0,
            runs: vec![],
        };
        let ran = vec![Ran {
            name: ScenarioName::Twist,
            result: Ok(outcome),
        }];
        let (finding, cell) = claim_row(&CLAIMS[2], &ran);
        assert!(
            finding.starts_with("twist (0/1 hold): FAIL a wheel keeps contact"),
            "{finding}"
        );
        assert!(!finding.contains("comfort"));
        assert_eq!(cell.text, Cell::pass(false).text);
        let (_, cell) = claim_row(&CLAIMS[3], &ran);
        assert_eq!(cell.text, "not checked", "no criterion of objective 4 ran");
    }
}
