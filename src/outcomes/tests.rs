use super::*;
use crate::session::Session;
use crate::world::World;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn names() -> ValueNames {
    let session = Session::open(&Default::default()).unwrap();
    ValueNames::read(&session.store, &session.queries).unwrap()
}

const REGIONS: [&str; 4] = ["bottom", "middle", "top", "above"];
const FORCES: [&str; 4] = ["none", "small", "medium", "large"];

/// A project-format table: every (shape, size) given, each grasp's outcome from `cell`.
fn project_table(pairs: &[(&str, &str)], cell: impl Fn(usize, usize) -> String) -> String {
    let mut text = String::from("shape,size,region,force,outcome\n");
    for (o, (shape, size)) in pairs.iter().enumerate() {
        for (g, (region, force)) in REGIONS
            .iter()
            .flat_map(|r| FORCES.iter().map(move |f| (r, f)))
            .enumerate()
        {
            text += &format!("{shape},{size},{region},{force},{}\n", cell(o, g));
        }
    }
    text
}

fn parse(text: &str) -> Result<TableWorld, TableError> {
    TableWorld::parse("t.csv", text.as_bytes(), &names())
}

#[test]
fn labels_map_onto_outcome_kinds() {
    assert_eq!(outcome_of_label("success").unwrap(), Outcome::Success);
    assert_eq!(
        outcome_of_label("Fail: No Contact").unwrap(),
        Outcome::GraspError
    );
    assert_eq!(
        outcome_of_label("fail: cannot reach object").unwrap(),
        Outcome::PositionError
    );
    assert_eq!(outcome_of_label("no contact").unwrap(), Outcome::GraspError);
    assert_eq!(outcome_of_label("lift_error").unwrap(), Outcome::LiftError);
    assert_eq!(
        outcome_of_label("fail: lift_error").unwrap(),
        Outcome::LiftError
    );
    let error = outcome_of_label("fail: no contcat")
        .unwrap_err()
        .to_string();
    assert!(error.contains("did you mean 'fail: no contact'"), "{error}");
}

#[test]
fn the_papers_table_i_is_read_with_its_spellings() {
    let mut text = String::from("Shape\tSize\tGrasp Region\tGrip Force\tError\n");
    let forces = ["no force", "small", "medium", "large"];
    for (shape, size) in [("cylinder", "small"), ("rectangle", "large")] {
        for region in ["Bottom", "Middle", "Top", "Above"] {
            for force in forces {
                let error = match (region, force) {
                    ("Top", "medium") => "success",
                    ("Above", _) => "fail: cannot reach object",
                    _ => "fail: no contact",
                };
                text += &format!("{shape}\t{size}\t{region}\t{force}\t{error}\n");
            }
        }
    }
    let world = parse(&text).unwrap();
    let ids: Vec<&str> = world.objects.iter().map(|o| o.id.as_str()).collect();
    assert_eq!(ids, ["cylinder-small", "box-large"]);
    assert_eq!(world.p_success, None);
    let top_medium = Grasp::new(Region::Top, Force::Medium);
    assert_eq!(world.best_grasps(), vec![vec![top_medium]; 2]);
    let above_none = Grasp::new(Region::Above, Force::NoForce);
    assert_eq!(
        world.table.outcomes[1][above_none.index()],
        Outcome::PositionError
    );
    assert_eq!(world.table.outcomes[1][0], Outcome::GraspError);
}

#[test]
fn objects_come_in_table_order_and_draw_nothing() {
    let text = project_table(&[("box", "small"), ("cylinder", "large")], |o, g| {
        if g == o { "success" } else { "grasp_error" }.to_owned()
    });
    let world = parse(&text).unwrap();
    assert_eq!(world.table.objects, ["box-small", "cylinder-large"]);
    let perceived = world.perceived();
    assert_eq!(perceived[1].index, 1);
    assert_eq!(local_name(perceived[1].shape.as_str()), "cylinder");
    let mut rng = StdRng::seed_from_u64(3);
    let mut untouched = StdRng::seed_from_u64(3);
    assert_eq!(world.outcome(1, Grasp::ALL[1], &mut rng), Outcome::Success);
    assert_eq!(
        world.outcome(1, Grasp::ALL[0], &mut rng),
        Outcome::GraspError
    );
    assert_eq!(rng.random::<u64>(), untouched.random::<u64>());
}

#[test]
fn a_dataset_csv_keys_objects_by_their_column() {
    let mut text = String::from(
        "object,shape,size,region,force,force_newtons,mass_kg,friction,outcome,lift_height_m\n",
    );
    for object in ["mug-a", "mug-b"] {
        for region in REGIONS {
            for force in FORCES {
                text +=
                    &format!("{object},cylinder,small,{region},{force},1,0.3,0.5,lift_error,0\n");
            }
        }
    }
    let world = parse(&text).unwrap();
    assert_eq!(world.table.objects, ["mug-a", "mug-b"]);
    assert!(world.best_grasps().iter().all(Vec::is_empty));
    let twisted = text.replacen(
        "mug-b,cylinder,small,bottom,none",
        "mug-b,box,small,bottom,none",
        1,
    );
    let error = parse(&twisted).unwrap_err();
    assert_eq!(
        error.line,
        Some(19),
        "the row after the first, which says box"
    );
    assert!(
        error.message.contains("one shape and size per object"),
        "{error}"
    );
}

#[test]
fn p_success_makes_the_table_stochastic() {
    let mut text = project_table(&[("box", "small")], |_, g| {
        let p = match g {
            0 => "1",
            1 => "0.25",
            _ => "0",
        };
        format!("position_error,{p}")
    });
    text = text.replacen("outcome\n", "outcome,p_success\n", 1);
    let world = parse(&text).unwrap();
    assert_eq!(world.best_grasps(), vec![vec![Grasp::ALL[0]]]);
    let draws = |seed| {
        let mut rng = StdRng::seed_from_u64(seed);
        (0..4000)
            .map(|_| world.outcome(0, Grasp::ALL[1], &mut rng))
            .collect::<Vec<_>>()
    };
    let outcomes = draws(7);
    assert_eq!(
        outcomes,
        draws(7),
        "the same stream gives the same outcomes"
    );
    let successes = outcomes.iter().filter(|o| o.is_success()).count();
    // 4000 Bernoulli(0.25) draws: mean 1000, standard deviation 27.4; 4 of them either side.
    assert!((890..=1110).contains(&successes), "{successes}");
    assert!(
        outcomes
            .iter()
            .all(|o| matches!(o, Outcome::Success | Outcome::PositionError))
    );
    let mut rng = StdRng::seed_from_u64(1);
    assert_eq!(world.outcome(0, Grasp::ALL[0], &mut rng), Outcome::Success);
    assert_eq!(
        world.outcome(0, Grasp::ALL[5], &mut rng),
        Outcome::PositionError
    );
}

#[test]
fn bad_tables_name_the_line_and_what_was_expected() {
    let good = project_table(&[("box", "small")], |_, _| "success".to_owned());
    let cases = [
        (
            good.replacen(
                "box,small,top,medium,success",
                "box,small,top,medium,fail: no contcat",
                1,
            ),
            "t.csv:12: unknown outcome 'fail: no contcat'",
        ),
        (
            good.replacen("box,small,top,medium", "box,small,top,medum", 1),
            "t.csv:12: unknown force 'medum'",
        ),
        (
            good.replacen("box,small,top,medium", "bx,small,top,medium", 1),
            "t.csv:12: unknown shape 'bx'",
        ),
        (
            good.replacen("box,small,top,medium", "box,small,top,large", 1),
            "t.csv:13: repeated row for box-small top/large (first at line 12)",
        ),
        (
            good.replacen(
                "shape,size,region,force,outcome",
                "shape,size,where,force,outcome",
                1,
            ),
            "t.csv:1: unknown header",
        ),
        (
            good.replacen("box,small,top,medium,success\n", "", 1),
            "t.csv: object box-small has no row for 1 of the 16 grasps (top/medium)",
        ),
        (
            String::from("shape,size,region,force,outcome\n"),
            "t.csv: no rows",
        ),
        (
            good.replacen("outcome\n", "outcome,p_success\n", 1)
                .replacen(",success\n", ",success,1.5\n", 1),
            "t.csv:2: p_success '1.5' is out of range: expected a probability from 0 to 1",
        ),
    ];
    for (text, expected) in cases {
        let error = parse(&text).unwrap_err().to_string();
        assert!(error.starts_with(expected), "{error}\nexpected {expected}");
    }
}

#[test]
fn the_readme_documents_every_label() {
    let readme = include_str!("../../README.md");
    for (label, outcome) in OUTCOME_LABELS {
        let row = format!("| `{label}` | `{}` |", outcome.name());
        assert!(readme.contains(&row), "README lacks the row {row}");
    }
}
