//! The book-search robot end to end, seeded and deterministic: the paper's outcomes for its
//! three decisions, and whole missions.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail by panicking"
)]

use crate::common;

use satisfice_book_search::{ROOMS, Robot, Step, World};

#[test]
fn decide_on_objects_chooses_objects_5_and_6() {
    let mut robot = Robot::new().unwrap();
    let world = World::paper(None);
    for seed in 0..50 {
        let choice = robot.decide_objects(&world.rooms[1], seed);
        assert!(choice.accepted);
        assert_eq!(choice.objects, ["object_5", "object_6"], "seed {seed}");
    }
}

#[test]
fn decide_on_room_takes_three_or_four_iterations_running_take_the_best_each_time() {
    let mut robot = Robot::new().unwrap();
    let world = World::paper(None);
    let mut iterations = Vec::new();
    for seed in 0..50 {
        let c = robot.decide_room(&world, seed);
        let room = c.room.clone().unwrap();
        assert!(
            room == "bedroom" || room == "living_room",
            "seed {seed}: {room}"
        );
        assert!(
            c.iterations == 3 || c.iterations == 4,
            "seed {seed}: {}",
            c.iterations
        );
        assert_eq!(
            c.nested_runs, c.iterations,
            "take-the-best once per iteration"
        );
        assert_eq!(c.cues[0], ["/visited"]);
        assert_eq!(c.cues[1], ["/habits"]);
        assert_eq!(c.cues.last().unwrap(), &["/distance"]);
        iterations.push(c.iterations);
    }
    assert!(iterations.contains(&3) && iterations.contains(&4));
    let mean = f64::from(iterations.iter().sum::<u32>()) / iterations.len() as f64;
    assert!((3.3..=3.7).contains(&mean), "mean {mean}");

    // The experiment measures the same thing.
    let e = robot.experiment(50, 0, |_| {}).unwrap();
    assert_eq!(e.room_iterations, iterations);
    assert_eq!(e.ttb_runs, u64::from(iterations.iter().sum::<u32>()));
    // Every trial chose the same objects, and the report says so from the count.
    assert_eq!(
        e.objects_choices,
        [(vec!["object_5".to_owned(), "object_6".to_owned()], 50)]
    );
    // Take-the-best's iterations are measured: each run takes one (it chooses the most
    // valid cue at once), so they equal its runs here.
    assert_eq!(e.ttb_iterations, e.ttb_runs);
    let text = e.render();
    assert!(
        text.contains("object_5, object_6 in 50 of 50 trials"),
        "{text}"
    );
    let report = e.render();
    assert!(
        report.contains("Decide-On-Room") && report.contains("3690 ms"),
        "{report}"
    );
}

#[test]
fn a_mission_finds_the_book_in_any_room() {
    let mut robot = Robot::new().unwrap();
    for room in ROOMS {
        for seed in 0..5 {
            let mission = robot.mission(World::paper(Some(room)), seed);
            assert_eq!(
                mission.found,
                Some((room.to_owned(), "object_5".to_owned())),
                "book in {room}, seed {seed}:\n{}",
                mission.render()
            );
            assert_eq!(mission.visited.last().map(String::as_str), Some(room));
            // Every room is searched at most once, and the search stops at the book.
            let mut seen = mission.visited.clone();
            seen.dedup();
            assert_eq!(seen.len(), mission.visited.len());
            assert!(matches!(
                mission.steps.last(),
                Some(Step::Inspect { is_book: true, .. })
            ));
            assert!(mission.render().contains("found the book"));
        }
    }
}

#[test]
fn a_mission_without_a_book_searches_every_room_and_says_so() {
    let mut robot = Robot::new().unwrap();
    let mission = robot.mission(World::paper(None), 3);
    assert_eq!(mission.found, None);
    let mut visited = mission.visited.clone();
    visited.sort();
    let mut all: Vec<String> = ROOMS.iter().map(|r| (*r).to_owned()).collect();
    all.sort();
    assert_eq!(visited, all);
    let text = mission.render();
    assert!(text.contains("not found"), "{text}");
}

#[test]
fn the_demo_command_prints_the_report_and_a_mission() {
    let (code, out, err) =
        common::run(&["demo", "--trials", "10", "--seed", "4", "--book", "kitchen"]);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "The paper's experiment: 10 trials",
        "Decide-On-Room",
        "Take-The-Best",
        "Decide-On-Objects",
        "iterations over 10 trials",
        "found the book: object_5 in the kitchen",
    ] {
        assert!(out.contains(needle), "missing {needle:?} in\n{out}");
    }
    let (code, _, err) = common::run(&["demo", "--trials", "1", "--book", "garage"]);
    assert_eq!(code, 1);
    assert!(err.contains("no room `garage`"), "{err}");
}
