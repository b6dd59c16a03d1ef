// satisfice for C++17: RAII handles over the C ABI (satisfice.h), errors as exceptions, cues as
// std::function. Header-only; link the program with libsatisfice_c (static or shared).
//
// Every failing call throws satisfice::Error, which carries the C status and every diagnostic
// (code, message, help, file, line, column). A rejected decision is not an error: read
// Decision::accepted and Decision::reason_code. An exception thrown by a cue is caught at the
// boundary and rejects the decision with reason `cue_failed` and the exception's what().
//
// Threads: Catalog, Program and Binding may be shared between threads; a Machine is used by
// one thread at a time.

#ifndef SATISFICE_HPP
#define SATISFICE_HPP

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "satisfice.h"

namespace satisfice {

// One diagnostic of a failed call.
struct Diagnostic {
    std::string code;
    std::string severity;
    std::string message;
    std::string help;
    std::string file;
    std::uint32_t line = 0;
    std::uint32_t column = 0;
};

// A failed call: its status and diagnostics; what() lists them, one per line.
class Error : public std::runtime_error {
  public:
    Error(SatisficeStatus status, std::string what, std::vector<Diagnostic> diagnostics)
        : std::runtime_error(std::move(what)), status_(status), diagnostics_(std::move(diagnostics)) {}
    SatisficeStatus status() const noexcept { return status_; }
    const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

  private:
    SatisficeStatus status_;
    std::vector<Diagnostic> diagnostics_;
};

namespace detail {

// Throws for a failed status. Call it after the C function returns, so that `error` is the
// value the function wrote.
inline void check(SatisficeStatus status, SatisficeError* error) {
    if (status == SATISFICE_STATUS_OK) return;
    std::vector<Diagnostic> diagnostics;
    std::string what = "satisfice: status " + std::to_string(static_cast<int>(status));
    if (error != nullptr) {
        what = satisfice_error_message(error);
        std::size_t n = satisfice_error_count(error);
        for (std::size_t i = 0; i < n; ++i) {
            SatisficeDiagnostic d;
            if (satisfice_error_get(error, i, &d) != SATISFICE_STATUS_OK) continue;
            diagnostics.push_back({d.code, d.severity, d.message, d.help, d.file, d.line, d.column});
        }
        satisfice_error_free(error);
    }
    throw Error(status, what, std::move(diagnostics));
}

template <typename T, SatisficeStatus (*Free)(T*)>
struct Deleter {
    void operator()(T* p) const noexcept { Free(p); }
};

inline std::vector<const char*> c_strings(const std::vector<std::string>& items) {
    std::vector<const char*> out;
    out.reserve(items.size());
    for (const auto& s : items) out.push_back(s.c_str());
    return out;
}

}  // namespace detail

// A cue: write one value per chosen alternative (`choice[0..n]`) into `values`. `next_random`
// draws from the run's seeded stream, for cues that must replay with the seed.
using CueFn = std::function<void(const std::uint32_t* choice, std::size_t n, double* values,
                                 const std::function<double()>& next_random)>;

class Program;

// The cues a program is given, bound by name.
class Binding {
  public:
    std::size_t size() const noexcept { return size_; }
    const SatisficeBinding* get() const noexcept { return handle_.get(); }

  private:
    friend class Program;
    Binding(SatisficeBinding* handle, std::size_t size)
        : handle_(handle, detail::Deleter<SatisficeBinding, satisfice_binding_free>()), size_(size) {}
    std::shared_ptr<SatisficeBinding> handle_;
    std::size_t size_;
};

// A compiled decision.
class Program {
  public:
    // Loads a program artifact (JSON) from a file.
    static Program load(const std::string& path) {
        SatisficeProgram* p = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_program_load(path.c_str(), &p, &e);
        detail::check(status, e);
        return Program(p);
    }
    // Loads a program artifact from its JSON text.
    static Program from_json(const std::string& json) {
        SatisficeProgram* p = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_program_from_json(json.c_str(), &p, &e);
        detail::check(status, e);
        return Program(p);
    }
    // Saves the artifact (through a temporary file and a rename).
    void save(const std::string& path) const {
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_program_save(get(), path.c_str(), &e);
        detail::check(status, e);
    }
    std::string to_json() const {
        char* text = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_program_to_json(get(), &text, &e);
        detail::check(status, e);
        std::string out(text);
        satisfice_string_free(text);
        return out;
    }
    // The named alternatives (empty when the host supplies them).
    std::vector<std::string> alternatives() const {
        std::vector<std::string> out;
        for (std::size_t i = 0, n = satisfice_program_alternative_count(get()); i < n; ++i)
            out.emplace_back(satisfice_program_alternative_name(get(), i));
        return out;
    }
    // The cues the host supplies.
    std::vector<std::string> cues() const {
        std::vector<std::string> out;
        for (std::size_t i = 0, n = satisfice_program_cue_count(get()); i < n; ++i)
            out.emplace_back(satisfice_program_cue_name(get(), i));
        return out;
    }
    // Binds the cues by name: the i-th name is supplied by the i-th CueFn at each run.
    Binding bind(const std::vector<std::string>& names) const {
        auto c = detail::c_strings(names);
        SatisficeBinding* b = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_program_bind(get(), c.data(), c.size(), &b, &e);
        detail::check(status, e);
        return Binding(b, names.size());
    }
    const SatisficeProgram* get() const noexcept { return handle_.get(); }

  private:
    friend class Catalog;
    explicit Program(SatisficeProgram* handle)
        : handle_(handle, detail::Deleter<SatisficeProgram, satisfice_program_free>()) {}
    std::shared_ptr<SatisficeProgram> handle_;
};

// Manifests, ready to compile and assemble decisions.
class Catalog {
  public:
    // Opens manifest files or folders.
    static Catalog open(const std::vector<std::string>& paths) {
        auto c = detail::c_strings(paths);
        SatisficeCatalog* cat = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_open(c.data(), c.size(), &cat, &e);
        detail::check(status, e);
        return Catalog(cat);
    }
    // Opens manifests given as (name, text) pairs.
    static Catalog from_texts(const std::vector<std::pair<std::string, std::string>>& files) {
        std::vector<const char*> names, texts;
        for (const auto& f : files) {
            names.push_back(f.first.c_str());
            texts.push_back(f.second.c_str());
        }
        SatisficeCatalog* cat = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_from_texts(names.data(), texts.data(), files.size(), &cat, &e);
        detail::check(status, e);
        return Catalog(cat);
    }
    // The shipped libraries and the paper's decisions.
    static Catalog shipped() {
        SatisficeCatalog* cat = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_shipped(&cat, &e);
        detail::check(status, e);
        return Catalog(cat);
    }
    // Compiles a decision of the catalog.
    Program compile(const std::string& id) const {
        SatisficeProgram* p = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_compile(handle_.get(), id.c_str(), &p, &e);
        detail::check(status, e);
        return Program(p);
    }
    // Assembles a decision manifest's TOML at run time against the catalog.
    Program assemble(const std::string& decision_toml) const {
        SatisficeProgram* p = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_assemble(handle_.get(), decision_toml.c_str(), &p, &e);
        detail::check(status, e);
        return Program(p);
    }
    // Assembles it with the open slots measured on cue values: for each cue of the gap, its
    // name and one value per alternative in gap order (satisfice_catalog_assemble_with_data).
    Program assemble(const std::string& decision_toml,
                     const std::vector<std::pair<std::string, std::vector<double>>>& cues) const {
        std::vector<const char*> names;
        std::vector<double> values;
        const std::size_t alternatives = cues.empty() ? 0 : cues.front().second.size();
        for (const auto& cue : cues) {
            if (cue.second.size() != alternatives) {
                throw Error(SATISFICE_STATUS_INVALID_ARGUMENT,
                            "satisfice: every cue needs one value per alternative",
                            {{"capi::invalid-argument", "error",
                              "every cue needs one value per alternative",
                              "give each cue as many values as the gap has alternatives", "", 0, 0}});
            }
            names.push_back(cue.first.c_str());
            values.insert(values.end(), cue.second.begin(), cue.second.end());
        }
        SatisficeProgram* p = nullptr;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_catalog_assemble_with_data(
            handle_.get(), decision_toml.c_str(), names.data(), values.data(), names.size(),
            alternatives, &p, &e);
        detail::check(status, e);
        return Program(p);
    }

  private:
    explicit Catalog(SatisficeCatalog* handle)
        : handle_(handle, detail::Deleter<SatisficeCatalog, satisfice_catalog_free>()) {}
    std::shared_ptr<SatisficeCatalog> handle_;
};

// What a run decided.
struct Decision {
    bool accepted = false;
    std::uint32_t iterations = 0;
    std::uint32_t nested_runs = 0;
    std::vector<std::uint32_t> choice;
    std::string reason_code;
    std::string reason_message;
    // What the last choice of a rejected decision failed, in words, or empty.
    std::string unmet;
};

// The reusable state of runs; one thread at a time.
class Machine {
  public:
    Machine() {
        SatisficeMachine* m = nullptr;
        detail::check(satisfice_machine_new(&m), nullptr);
        handle_.reset(m);
    }
    // Runs `program` with `cues` in the binding's order. `alternatives` is the number of
    // alternatives for a program whose alternatives the host supplies (0 otherwise).
    Decision run(const Program& program, const Binding& binding, std::vector<CueFn>& cues,
                 std::uint64_t seed, std::size_t alternatives = 0) {
        run_into(program, binding, cues, seed, alternatives, last_);
        return last_;
    }
    // As run, into a Decision the caller reuses (no allocation once its vectors have grown).
    void run_into(const Program& program, const Binding& binding, std::vector<CueFn>& cues,
                  std::uint64_t seed, std::size_t alternatives, Decision& out) {
        trampolines_.resize(cues.size());
        for (std::size_t i = 0; i < cues.size(); ++i) trampolines_[i] = {trampoline, &cues[i]};
        SatisficeDecision d;
        SatisficeError* e = nullptr;
        const SatisficeStatus status = satisfice_machine_run(handle_.get(), program.get(), binding.get(), trampolines_.data(),
                                            trampolines_.size(), seed, alternatives, &d, &e);
        detail::check(status, e);
        out.accepted = d.accepted;
        out.iterations = d.iterations;
        out.nested_runs = d.nested_runs;
        out.choice.assign(d.choice, d.choice + d.choice_len);
        out.reason_code.assign(d.reason_code);
        out.reason_message.assign(d.reason_message);
        out.unmet.assign(d.unmet);
    }

  private:
    static std::int32_t trampoline(void* user, const std::uint32_t* choice, std::size_t n, SatisficeRng* rng,
                                   double* values, char* message, std::size_t capacity) {
        try {
            const std::function<double()> next = [rng] { return satisfice_rng_next_f64(rng); };
            (*static_cast<CueFn*>(user))(choice, n, values, next);
            return 0;
        } catch (const std::exception& ex) {
            if (capacity > 0) std::snprintf(message, capacity, "%s", ex.what());
        } catch (...) {
            if (capacity > 0) std::snprintf(message, capacity, "%s", "the cue threw");
        }
        return 1;
    }
    std::unique_ptr<SatisficeMachine, detail::Deleter<SatisficeMachine, satisfice_machine_free>> handle_;
    std::vector<SatisficeCue> trampolines_;
    Decision last_;
};

}  // namespace satisfice

#endif
