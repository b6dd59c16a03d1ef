// The paper's book-search robot, its two decisions driven from C++17 through satisfice.hpp:
// the same world, seeds and output as the C example and the Rust robot.
//
// Build: make. Run: ./book_search [MANIFESTS] (default ../../heuristics).

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "satisfice.hpp"

int main(int argc, char** argv) {
    const std::string manifests = argc > 1 ? argv[1] : "../../heuristics";
    try {
        auto catalog = satisfice::Catalog::open({manifests});
        auto room = catalog.compile("decide_on_room");
        auto objects = catalog.compile("decide_on_objects");
        auto room_binding = room.bind({"/visited", "/habits", "/doorway_status", "/distance"});
        auto object_binding = objects.bind({"/distance", "/visited", "/in_doorway", "/is_book"});

        // A cue over a table of values, one per alternative.
        auto table = [](std::vector<double> values) -> satisfice::CueFn {
            return [values](const std::uint32_t* choice, std::size_t n, double* out, const auto&) {
                for (std::size_t i = 0; i < n; ++i) out[i] = values.at(choice[i]);
            };
        };
        // `/distance`: -10 u, u uniform in [0, 1) from the run's seeded stream.
        satisfice::CueFn distance = [](const std::uint32_t*, std::size_t n, double* out,
                                       const std::function<double()>& next_random) {
            for (std::size_t i = 0; i < n; ++i) out[i] = -10.0 * next_random();
        };
        std::vector<satisfice::CueFn> room_cues = {
            table({1, 1, 1, 1}), table({0, 1, 1, 0}), table({0.5, 0.5, 0.5, 0.5}), distance};
        std::vector<satisfice::CueFn> object_cues = {
            distance, table({1, 1, 0, 0, 1, 1}), table({-1, -1, 1, 1, 1, 1}), table({0.8, -0.8, -2, 0.6, 0.6, 0.6})};

        satisfice::Machine machine;
        const auto rooms = room.alternatives();
        const auto names = objects.alternatives();
        satisfice::Decision d;
        for (std::uint64_t seed = 0; seed < 5; ++seed) {
            machine.run_into(room, room_binding, room_cues, seed, 0, d);
            std::cout << "seed " << seed << ": decide_on_room -> ";
            if (d.accepted) {
                std::cout << rooms.at(d.choice.at(0)) << " (" << d.iterations << " iterations)";
            } else {
                std::cout << "rejected: " << d.reason_code;
            }
            machine.run_into(objects, object_binding, object_cues, seed, 0, d);
            std::cout << "; decide_on_objects ->";
            for (auto i : d.choice) std::cout << ' ' << names.at(i);
            std::cout << '\n';
        }

        // A cue that throws rejects the decision, naming the cue and keeping the message.
        std::vector<satisfice::CueFn> failing = object_cues;
        failing[3] = [](const std::uint32_t*, std::size_t, double*, const auto&) {
            throw std::runtime_error("the book detector is offline");
        };
        machine.run_into(objects, object_binding, failing, 0, 0, d);
        std::cout << "a failing cue: " << d.reason_code << ": " << d.reason_message << '\n';

        // Manifest mistakes are exceptions with every diagnostic.
        try {
            satisfice::Catalog::from_texts({{"broken.toml", "kind = \"decision\"\nid = 3\n"}});
        } catch (const satisfice::Error& e) {
            const auto& first = e.diagnostics().at(0);
            std::cout << "broken.toml: " << first.code << " at " << first.file << ':' << first.line << ':'
                      << first.column << '\n';
        }
    } catch (const satisfice::Error& e) {
        std::cerr << e.what() << '\n';
        return 1;
    }
    return 0;
}
