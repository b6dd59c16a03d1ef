"""The Python package against the paper and the Rust robot: run from the repository's root
after `pip install ./python` (`.ci/run` does it in a fresh virtual environment)."""

import importlib
import json
import os
import subprocess

import pytest

import satisfice

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def need(module):
    """The module, or a skip pytest reports; under CI (which installs it) a missing one fails."""
    if os.environ.get("CI"):
        return importlib.import_module(module)
    return pytest.importorskip(module)


HEURISTICS = os.path.join(ROOT, "heuristics")


def paper_objects():
    return {
        "/distance": [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0],
        "/visited": [1, 1, 0, 0, 1, 1],
        "/in_doorway": [-1, -1, 1, 1, 1, 1],
        "/is_book": [0.8, -0.8, -2.0, 0.6, 0.6, 0.6],
    }


def test_decide_on_objects_chooses_objects_5_and_6():
    catalog = satisfice.Catalog.open([HEURISTICS])
    program = catalog.compile("decide_on_objects")
    assert program.alternatives == [f"object_{i}" for i in range(1, 7)]
    d = satisfice.Machine().run(program, paper_objects())
    assert d.accepted
    assert d.choice == ["object_5", "object_6"]


def rooms(machine, program, seed):
    # The robot's /distance: -10 u per alternative, u from the run's seeded stream.
    def distance(choice, stream):
        return [-10.0 * stream() for _ in choice]

    return machine.run(
        program,
        {
            "/visited": [1.0, 1.0, 1.0, 1.0],
            "/habits": [0.0, 1.0, 1.0, 0.0],
            "/doorway_status": [0.5, 0.5, 0.5, 0.5],
            "/distance": distance,
        },
        seed=seed,
    )


def test_decide_on_room_takes_3_or_4_iterations():
    program = satisfice.Catalog.shipped().compile("decide_on_room")
    machine = satisfice.Machine()
    for seed in range(20):
        d = rooms(machine, program, seed)
        assert d.accepted, d
        assert d.iterations in (3, 4), d
        assert d.choice[0] in ("bedroom", "living_room")


def test_numpy_arrays_are_read_in_place():
    np = need("numpy")
    program = satisfice.Catalog.shipped().compile("decide_on_objects")
    cues = {k: np.asarray(v, dtype=np.float64) for k, v in paper_objects().items()}
    d = satisfice.Machine().run(program, cues)
    assert d.choice == ["object_5", "object_6"]


def test_bad_manifests_raise_with_code_and_place():
    with pytest.raises(satisfice.SatisficeError) as e:
        satisfice.Catalog.from_texts({"broken.toml": 'kind = "decision"\nid = 3\n'})
    err = e.value
    codes = [d["code"] for d in err.diagnostics]
    assert "satisfice::schema::wrong-type" in codes
    wrong = next(d for d in err.diagnostics if d["code"] == "satisfice::schema::wrong-type")
    assert (wrong["file"], wrong["line"], wrong["column"]) == ("broken.toml", 2, 6)
    assert err.code == err.diagnostics[0]["code"]
    with pytest.raises(satisfice.SatisficeError) as e:
        satisfice.Catalog.shipped().compile("decide_on_kitchen")
    assert e.value.code == "satisfice::cli::no-such-decision"


def test_a_cue_that_raises_rejects_the_decision_and_keeps_the_exception():
    program = satisfice.Catalog.shipped().compile("decide_on_objects")
    cues = paper_objects()

    class DetectorOffline(RuntimeError):
        pass

    def is_book(choice, stream):
        raise DetectorOffline("the book detector is offline")

    cues["/is_book"] = is_book
    d = satisfice.Machine().run(program, cues)
    assert not d.accepted
    assert d.reason == "cue_failed"
    assert "/is_book" in d.reason_message and "offline" in d.reason_message
    assert isinstance(d.cue_error, DetectorOffline)
    ok = satisfice.Machine().run(program, paper_objects())
    assert ok.cue_error is None


def test_programs_save_load_and_explain():
    program = satisfice.Catalog.shipped().compile("decide_on_objects")
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"satisfice-py-{os.getpid()}.json")
    program.save(path)
    loaded = satisfice.Program.load(path)
    os.remove(path)
    assert loaded.cues == program.cues
    d, trace = satisfice.Machine().explain(loaded, paper_objects())
    assert d.choice == ["object_5", "object_6"]
    assert isinstance(trace, dict) and trace
    toml = open(os.path.join(HEURISTICS, "decisions", "decide_on_room.toml")).read()
    assembled = satisfice.Catalog.shipped().assemble(toml)
    assert assembled.alternatives == ["office", "bedroom", "living_room", "kitchen"]


def test_choices_equal_the_rust_robot_on_the_same_seeds():
    # The C example prints the Rust robot's decisions for seeds 0..4 (capi/tests/examples.rs
    # checks that); .ci/run builds it and points SATISFICE_C_EXAMPLE at it.
    example = os.environ.get("SATISFICE_C_EXAMPLE")
    if not example:
        if os.environ.get("CI"):
            pytest.fail("CI must set SATISFICE_C_EXAMPLE")
        pytest.skip("SATISFICE_C_EXAMPLE is not set")
    out = subprocess.run([example, HEURISTICS], capture_output=True, text=True, check=True).stdout
    catalog = satisfice.Catalog.open([HEURISTICS])
    room, objects = catalog.compile("decide_on_room"), catalog.compile("decide_on_objects")
    machine = satisfice.Machine()

    def distance(choice, stream):
        return [-10.0 * stream() for _ in choice]

    object_cues = dict(paper_objects(), **{"/distance": distance})
    for seed, line in enumerate(out.splitlines()[:5]):
        r = rooms(machine, room, seed)
        o = machine.run(objects, object_cues, seed=seed)
        ours = (
            f"seed {seed}: decide_on_room -> {r.choice[0]} ({r.iterations} iterations); "
            f"decide_on_objects -> {' '.join(o.choice)}"
        )
        assert ours == line


def test_tournament_on_a_csv_path_and_a_data_frame():
    csv = os.path.join(ROOT, "tests", "data", "tournament", "cities.csv")
    report = satisfice.tournament(csv, "population", object="city", named_only=True, shuffle=True)
    assert report["environment"]["objects"] == 10
    assert [n["name"] for n in report["named"]][0] == "take_the_best"
    pd = need("pandas")
    frame = pd.read_csv(csv)
    from_frame = satisfice.tournament(frame, "population", object="city", named_only=True, shuffle=True, name="cities")
    assert from_frame["named"] == report["named"]
    with pytest.raises(satisfice.SatisficeError) as e:
        satisfice.tournament(os.path.join(ROOT, "tests", "data", "tournament", "constant.csv"), "population", object="city")
    assert e.value.code == "satisfice::csv::constant-criterion"


def test_a_rejection_says_which_requirement_the_last_choice_failed():
    # Every alternative ties and is taken where one is required (issue #24, item 6).
    with open(os.path.join(ROOT, "tests", "data", "selection", "repeating.toml")) as f:
        text = f.read()
    catalog = satisfice.Catalog.from_texts({"repeating.toml": text})
    program = catalog.compile("stuck")
    d = satisfice.Machine().run(program, {"/score": [2.0, 2.0, 1.0], "/noise": [0.0, 0.0, 0.0]})
    assert not d.accepted
    # Lists are tables: the loop comes back to where it started and is rejected at once.
    assert d.reason == "repeats" and d.iterations == 2
    assert d.choice == ["a", "b", "c"]
    assert d.unmet == "a choice of 3 against the size requirement = 1"
    # Tallying counts positive values: only `a` has one, so it alone is taken and accepted.
    ok = satisfice.Machine().run(program, {"/score": [1.0, 0.0, 0.0], "/noise": [0.0, 0.0, 0.0]})
    assert ok.accepted and ok.unmet is None


def test_assembling_with_cue_values_measures_the_open_slots():
    # tests/data/lint/poor_choice: without data the open slots vote over the cues and take the
    # supplier the weighted additive rule ranks last; measured on the values, the pick takes
    # the one it ranks first.
    with open(os.path.join(ROOT, "tests", "data", "lint", "poor_choice", "decision.toml")) as f:
        toml = f.read()
    cues = {
        "/price": [10.0, 8.0, 6.0, 4.0, 2.0, 0.0],
        "/colour": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        "/logo": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        "/font": [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
    }
    catalog = satisfice.Catalog.shipped()
    fixed = satisfice.Machine().run(catalog.assemble(toml), cues)
    measured = satisfice.Machine().run(catalog.assemble(toml, cues=cues), cues)
    assert fixed.choice == ["s6"]
    assert measured.choice == ["s1"]
    with pytest.raises(ValueError, match="/font"):
        catalog.assemble(toml, cues={k: v for k, v in cues.items() if k != "/font"})


def test_assembling_checks_the_decision_as_check_does():
    # A value the schema rules out gets check's diagnostic, not "a bug in satisfice".
    toml = open(os.path.join(HEURISTICS, "decisions", "decide_on_room.toml")).read()
    assert "max_iterations = 16" in toml
    with pytest.raises(satisfice.SatisficeError) as e:
        satisfice.Catalog.shipped().assemble(toml.replace("max_iterations = 16", "max_iterations = 0"))
    assert e.value.code == "satisfice::schema::invalid-value"


def test_native_timing_runs_the_decision_and_refuses_callables():
    catalog = satisfice.Catalog.open([HEURISTICS])
    program = catalog.compile("decide_on_objects")
    machine = satisfice.Machine()
    per = machine._time_native(program, paper_objects(), 100)
    assert 0.0 < per < 0.01
    # The machine ran the decision: the next run from Python decides as before.
    assert machine.run(program, paper_objects()).choice == ["object_5", "object_6"]
    cues = dict(paper_objects(), **{"/distance": lambda choice, stream: [0.0 for _ in choice]})
    with pytest.raises(ValueError, match="callable"):
        machine._time_native(program, cues, 10)
    with pytest.raises(satisfice.SatisficeError, match="bind::cue-names"):
        machine._time_native(program, {"/distance": [1.0] * 6}, 10)


def test_a_run_that_is_not_well_formed_raises_instead_of_deciding():
    catalog = satisfice.Catalog.open([HEURISTICS])
    program = catalog.compile("decide_on_objects")
    machine = satisfice.Machine()
    n = len(program.alternatives)
    with pytest.raises(ValueError, match="run::invalid"):
        machine.run(program, paper_objects(), alternatives=n + 2)
    # The gap's own number is fine, and the machine still decides.
    assert machine.run(program, paper_objects(), alternatives=n).choice == ["object_5", "object_6"]
