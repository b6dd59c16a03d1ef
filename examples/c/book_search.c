/* The paper's book-search robot, its two decisions driven from C through satisfice's C ABI.
 *
 * It opens the manifests (the folder given as the first argument, default ../../heuristics),
 * compiles Decide-On-Room and Decide-On-Objects, binds their cues by name to C callbacks over
 * the paper's test world, and runs both decisions for seeds 0..4 in one reused machine. The
 * output is the Rust robot's (satisfice demo) on the same seeds. Then it shows what a manifest
 * mistake looks like from C: a diagnostic with its code, file, line and column.
 *
 * Build: make (see the Makefile; it builds the Rust library first). Run: ./book_search */

#include <stdio.h>
#include <string.h>

#include "satisfice.h"

/* The paper's world: six objects in every room, no room searched, both kinds of tableware
 * found (the bedroom and the living room fit the occupants' habits), no doorway known. */
static const double BOOK_CONFIDENCE[6] = {0.8, 0.2, 0.0, 0.6, 0.6, 0.6};
static const int IN_DOORWAY[6] = {1, 1, 0, 0, 0, 0};
static const int VISITED[6] = {0, 0, 1, 1, 0, 0};
static const double HABITS[4] = {0.0, 1.0, 1.0, 0.0}; /* office, bedroom, living_room, kitchen */

/* A cue that reads one value per alternative from a table (`user`). */
static int32_t table_cue(void *user, const uint32_t *choice, size_t n, SatisficeRng *rng,
                         double *values, char *message, size_t capacity) {
    const double *table = user;
    (void)rng;
    for (size_t i = 0; i < n; i++) {
        if (choice[i] >= 6) {
            snprintf(message, capacity, "no alternative %u", choice[i]);
            return 1;
        }
        values[i] = table[choice[i]];
    }
    return 0;
}

/* `/distance`: -10 u, u uniform in [0, 1) from the run's seeded stream (the prototype's
 * stand-in for path length, drawn afresh at each assessment). */
static int32_t distance_cue(void *user, const uint32_t *choice, size_t n, SatisficeRng *rng,
                            double *values, char *message, size_t capacity) {
    (void)user, (void)choice, (void)message, (void)capacity;
    for (size_t i = 0; i < n; i++) values[i] = -10.0 * satisfice_rng_next_f64(rng);
    return 0;
}

static void print_error(const char *what, SatisficeError *error) {
    SatisficeDiagnostic d;
    size_t count = satisfice_error_count(error);
    for (size_t i = 0; i < count; i++) {
        if (satisfice_error_get(error, i, &d) != SATISFICE_STATUS_OK) continue;
        printf("%s: %s at %s:%u:%u: %s\n", what, d.code, d.file, d.line, d.column, d.message);
    }
    satisfice_error_free(error);
}

static SatisficeProgram *compile(SatisficeCatalog *catalog, const char *id) {
    SatisficeProgram *program = NULL;
    SatisficeError *error = NULL;
    if (satisfice_catalog_compile(catalog, id, &program, &error) != SATISFICE_STATUS_OK) {
        print_error(id, error);
        return NULL;
    }
    return program;
}

int main(int argc, char **argv) {
    const char *manifests = argc > 1 ? argv[1] : "../../heuristics";
    SatisficeCatalog *catalog = NULL;
    SatisficeError *error = NULL;
    if (satisfice_catalog_open(&manifests, 1, &catalog, &error) != SATISFICE_STATUS_OK) {
        print_error("manifests", error);
        return 1;
    }
    SatisficeProgram *room = compile(catalog, "decide_on_room");
    SatisficeProgram *objects = compile(catalog, "decide_on_objects");
    if (!room || !objects) return 1;

    /* Cues are bound by name once; callbacks come in the same order at every run. */
    const char *room_names[] = {"/visited", "/habits", "/doorway_status", "/distance"};
    const char *object_names[] = {"/distance", "/visited", "/in_doorway", "/is_book"};
    SatisficeBinding *room_binding = NULL, *object_binding = NULL;
    if (satisfice_program_bind(room, room_names, 4, &room_binding, &error) != SATISFICE_STATUS_OK ||
        satisfice_program_bind(objects, object_names, 4, &object_binding, &error) != SATISFICE_STATUS_OK) {
        print_error("bind", error);
        return 1;
    }
    double room_visited[4] = {1, 1, 1, 1}, doorway[4] = {0.5, 0.5, 0.5, 0.5}, habits[4];
    double object_visited[6], in_doorway[6], is_book[6];
    memcpy(habits, HABITS, sizeof habits);
    for (int i = 0; i < 6; i++) {
        double c = BOOK_CONFIDENCE[i];
        object_visited[i] = VISITED[i] ? 0.0 : 1.0;
        in_doorway[i] = IN_DOORWAY[i] ? -1.0 : 1.0;
        is_book[i] = c == 0.0 ? -2.0 : c < 0.5 ? -1.0 + c : c;
    }
    SatisficeCue room_cues[4] = {
        {table_cue, room_visited}, {table_cue, habits}, {table_cue, doorway}, {distance_cue, NULL}};
    SatisficeCue object_cues[4] = {
        {distance_cue, NULL}, {table_cue, object_visited}, {table_cue, in_doorway}, {table_cue, is_book}};

    SatisficeMachine *machine = NULL;
    satisfice_machine_new(&machine);
    for (uint64_t seed = 0; seed < 5; seed++) {
        SatisficeDecision d;
        if (satisfice_machine_run(machine, room, room_binding, room_cues, 4, seed, 0, &d, &error) !=
            SATISFICE_STATUS_OK) {
            print_error("run", error);
            return 1;
        }
        printf("seed %llu: decide_on_room -> ", (unsigned long long)seed);
        if (d.accepted) {
            printf("%s (%u iterations)", satisfice_program_alternative_name(room, d.choice[0]), d.iterations);
        } else {
            printf("rejected: %s", d.reason_code);
        }
        if (satisfice_machine_run(machine, objects, object_binding, object_cues, 4, seed, 0, &d, &error) !=
            SATISFICE_STATUS_OK) {
            print_error("run", error);
            return 1;
        }
        printf("; decide_on_objects ->");
        for (size_t i = 0; i < d.choice_len; i++)
            printf(" %s", satisfice_program_alternative_name(objects, d.choice[i]));
        printf("\n");
    }

    /* A manifest mistake, as an embedder sees it. */
    const char *name = "broken.toml";
    const char *text =
        "kind = \"decision\"\nid = \"broken\"\nname = \"Broken\"\nsummary = \"A typo\"\n\n"
        "[gap]\nalternatives = [\"a\", \"b\"]\ncues = [{ id = \"/c\" }]\n\n[heuristic]\n"
        "update_alternatives = \"keep\"\nupdate_cues = \"fetch\"\nassess = \"all_cues\"\n"
        "aggregate = \"sum\"\norder = \"lexicographc\"\ntake = \"take_best\"\naccept = \"always\"\n";
    SatisficeCatalog *broken = NULL;
    if (satisfice_catalog_from_texts(&name, &text, 1, &broken, &error) == SATISFICE_STATUS_ERROR)
        print_error("broken.toml", error);

    /* Misuse is reported, not undefined: a freed handle is recognised. */
    satisfice_machine_free(machine);
    SatisficeDecision d;
    SatisficeStatus status = satisfice_machine_run(machine, room, room_binding, room_cues, 4, 0, 0, &d, NULL);
    printf("a run on a freed machine: status %d (SATISFICE_STATUS_INVALID_HANDLE is %d)\n", status,
           SATISFICE_STATUS_INVALID_HANDLE);

    satisfice_binding_free(room_binding);
    satisfice_binding_free(object_binding);
    satisfice_program_free(room);
    satisfice_program_free(objects);
    satisfice_catalog_free(catalog);
    /* Last: free what the library keeps for the process's life, so that a leak checker
     * reports nothing of satisfice's (ERRORS.md, "The C ABI under valgrind"). */
    satisfice_shutdown();
    return 0;
}
