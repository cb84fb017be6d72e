// ambc: compiles an actuator spec into a fixed-size C++ force model.
//
//   ambc check   SPEC...            parse and validate; no solving
//   ambc compile SPEC... -o DIR     write DIR/<name>/: <name>.hpp, <name>.json, ...
//   ambc outputs SPEC... [-o DIR]   the files compile would write, one a line
//   ambc report  SPEC [--json] [--html DIR]   the derived model, as text, JSON or a page
//   ambc fem     SPEC [-o DIR] [--mesh F]     finite-element check of the circuit model (gmsh, GetDP)
//   ambc help [COMMAND]
//
// Exit status (also in `ambc --help` and README.md): see kExitCodes below.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "ambc_version.hpp"
#include "emit/report/bias_report.hpp"
#include "emit/targets/dynamics_emitter.hpp"
#include "emit/report/html_report.hpp"
#include "emit/report/json_report.hpp"
#include "emit/io/output_plan.hpp"
#include "emit/io/output_writer.hpp"
#include "emit/report/text_report.hpp"
#include "emit/report/gnuplot.hpp"
#include "fem/fem_check.hpp"
#include "interruption.hpp"
#include "ir/diagnostics.hpp"
#include "pipeline.hpp"
#include "frontend/spec_reader.hpp"

namespace {

namespace fs = std::filesystem;

enum Exit : int {
    exit_ok = 0,
    exit_io = 1,        // a file (or standard output) could not be read or written; or an internal error
    exit_bad_spec = 2,  // a spec is wrong: file:line:col diagnostics on stderr
    exit_usage = 64,    // the command line is wrong (EX_USAGE of sysexits.h)
};

constexpr const char* kExitCodes =
    "Exit status:\n"
    "  0   success\n"
    "  1   a file could not be read or written (standard output included), or an internal error\n"
    "  2   a spec is wrong (file:line:col: error: ... on stderr); nothing is written\n"
    "  64  the command line is wrong\n";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Everything for stdout goes through here, so that a failed write (a full
// disk, a closed pipe, > /dev/full) is an error and not lost output.
class Stdout {
public:
    void write(const std::string& text) {
        if (text.empty()) return;
        if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() && error_ == 0) error_ = errno ? errno : EIO;
    }
    // Throws when anything written so far did not arrive.
    void finish() {
        if (std::fflush(stdout) != 0 && error_ == 0) error_ = errno ? errno : EIO;
        if (error_ == 0 && std::ferror(stdout)) error_ = EIO;
        if (error_ != 0) throw std::runtime_error(std::string("cannot write to standard output: ") + std::strerror(error_));
    }

private:
    int error_ = 0;
};

Stdout out;

// Progress of long work on stderr, whether or not stderr is a terminal: a
// stage that runs longer than `delay` is announced, then every ten seconds
// again with the time so far, and its end with the time it took. --verbose
// announces every stage at once; --quiet passes no Progress at all.
class StderrProgress final : public ambc::Progress {
public:
    StderrProgress(bool verbose, std::chrono::milliseconds delay)
        : verbose_(verbose), delay_(delay), terminal_(::isatty(STDERR_FILENO) != 0), watcher_([this] { watch(); }) {}

    ~StderrProgress() override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;
        }
        wake_.notify_all();
        watcher_.join();
    }

    void begin(const std::string& spec, const std::string& stage) override {
        std::lock_guard<std::mutex> lock(mutex_);
        spec_ = spec;
        stage_ = stage;
        active_ = true;
        started_ = Clock::now();
        announced_ = false;
        if (verbose_) announce_locked(started_);
        wake_.notify_all();
    }

    void end() override {
        std::lock_guard<std::mutex> lock(mutex_);
        if (announced_) print_locked(fmt::format("{} done ({:.1f} s)", stage_, seconds_since(started_)));
        active_ = false;
        total_ = 0;
    }

    void advance(std::size_t done, std::size_t total) override {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = done;
        total_ = total;
    }

private:
    using Clock = std::chrono::steady_clock;

    static double seconds_since(Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    }

    void print_locked(const std::string& text) {
        // On a terminal, clear whatever a progress bar left on the line first.
        std::fprintf(stderr, "%sambc: %s: %s\n", terminal_ ? "\r\033[K" : "", spec_.c_str(), text.c_str());
        std::fflush(stderr);
    }

    void announce_locked(Clock::time_point now) {
        print_locked(stage_ + " ...");
        announced_ = true;
        next_report_ = now + std::chrono::seconds(10);
    }

    void watch() {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!stopping_) {
            wake_.wait_for(lock, std::chrono::milliseconds(200));
            if (!active_ || stopping_) continue;
            const auto now = Clock::now();
            if (!announced_ && now - started_ >= delay_) announce_locked(now);
            else if (announced_ && now >= next_report_) {
                const std::string count = total_ > 0 ? fmt::format("{} of {} cases, ", done_, total_) : std::string();
                print_locked(fmt::format("{} ({}{:.0f} s so far)", stage_, count, seconds_since(started_)));
                next_report_ += std::chrono::seconds(10);
            }
        }
    }

    const bool verbose_;
    const std::chrono::milliseconds delay_;
    const bool terminal_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::string spec_, stage_;
    bool active_ = false, announced_ = false, stopping_ = false;
    std::size_t done_ = 0, total_ = 0;  // the stage's pieces of work, when it counts them
    Clock::time_point started_, next_report_;
    std::thread watcher_;  // last: it starts once everything above exists
};

// "gen/" + "radial8/radial8.hpp" -> "gen/radial8/radial8.hpp", never "gen//...".
std::string shown_path(const std::string& dir, const std::string& relative) {
    return (fs::path(dir) / relative).lexically_normal().string();
}

void require_directory_name(const std::string& dir, const std::string& option) {
    if (dir.empty()) throw UsageError(option + ": the directory name is empty");
}

// CLI::Range lets NaN through (every comparison with it is false): a number
// must be finite and in [lo, hi].
CLI::Validator finite_in(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            double value = 0;
            std::size_t used = 0;
            try {
                value = std::stod(text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != text.size() || !std::isfinite(value) || value < lo || value > hi)
                return fmt::format("{} is not a number from {:g} to {:g}", text, lo, hi);
            return std::string();
        },
        fmt::format("NUMBER in [{:g} - {:g}]", lo, hi));
}

// The files `ambc fem` writes into its folder, each with its fingerprint's style.
const std::vector<std::pair<std::string, ambc::emit::Fingerprint>>& fem_outputs() {
    static const std::vector<std::pair<std::string, ambc::emit::Fingerprint>> files = {
        {"fem.json", ambc::emit::Fingerprint::json_member},
        {"model.geo", ambc::emit::Fingerprint::line_comment},
        {"model.pro", ambc::emit::Fingerprint::line_comment},
        {"fem_forces.svg", ambc::emit::Fingerprint::markup_comment}};
    return files;
}

std::string spec_name_of(const std::string& path) {
    return fs::path(path).filename().string();
}

// Reads every spec, collecting every spec's diagnostics before giving up.
std::vector<ambc::ir::Actuator> read_specs(const std::vector<std::string>& paths, ambc::Progress* progress) {
    std::vector<ambc::ir::Actuator> actuators;
    std::vector<ambc::Diagnostic> problems;
    bool only_unreadable = true;
    for (const auto& path : paths) {
        try {
            ambc::ProgressStage stage(progress, spec_name_of(path), "reading the spec");
            actuators.push_back(ambc::spec::read_spec_file(path));
        } catch (const ambc::SpecFileError& e) {
            problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
        } catch (const ambc::SpecError& e) {
            problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
            only_unreadable = false;
        }
    }
    if (!problems.empty()) {
        if (only_unreadable) throw ambc::SpecFileError(std::move(problems));
        throw ambc::SpecError(std::move(problems));
    }
    return actuators;
}

// Two specs that would write the same folder are refused before anything is
// solved or written: the same file twice is a slip on the command line, two
// files with one name would replace each other's output.
void refuse_shared_names(const std::vector<std::string>& paths, const std::vector<ambc::ir::Actuator>& actuators) {
    std::vector<ambc::Diagnostic> problems;
    for (std::size_t i = 0; i < actuators.size(); ++i)
        for (std::size_t j = 0; j < i; ++j) {
            if (actuators[i].name != actuators[j].name) continue;
            std::error_code ec;
            if (fs::equivalent(paths[i], paths[j], ec))
                throw UsageError(fmt::format("{} is given twice", paths[i]));
            problems.push_back({ambc::SourceLocation{paths[i], 0, 0},
                                fmt::format("its name '{}' is also that of {}: both would write the folder {}/",
                                            actuators[i].name, paths[j], actuators[i].name)});
            break;
        }
    if (!problems.empty()) throw ambc::SpecError(std::move(problems));
}

std::string counted(std::size_t n, const std::string& what) {
    return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
}

std::string counts_text(const ambc::model::MagneticModel& model) {
    return counted(model.pole_count, "pole") + ", " + counted(model.actuator.coils.sets.size(), "coil") + ", " +
           counted(model.current_count, "independent current");
}

enum class Verbosity { quiet, normal, verbose };

int run(CLI::App& app, int argc, char** argv) {
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("ambc ") + ambc::version);
    app.footer(kExitCodes);

    bool quiet = false, verbose = false;
    app.add_flag("-q,--quiet", quiet, "no progress and no summary; only warnings and errors");
    app.add_flag("-v,--verbose", verbose, "every stage of the work on stderr, with its time");

    std::vector<std::string> specs;
    std::string output_dir = "generated";
    bool as_json = false;
    std::string html_dir;
    bool html_given = false;

    auto* check = app.add_subcommand("check", "Parse and validate specs (no solving); errors as file:line:col");
    check->add_option("spec", specs, "actuator spec (YAML)")->required();
    auto* compile = app.add_subcommand("compile", "Generate the C++ headers and JSON report of each spec");
    compile->add_option("spec", specs, "actuator spec (YAML)")->required();
    auto* output_option = compile->add_option("-o,--output", output_dir, "output directory (default: generated)");
    auto* outputs = app.add_subcommand("outputs", "List the files `compile` writes for each spec, one a line (no solving)");
    outputs->add_option("spec", specs, "actuator spec (YAML)")->required();
    auto* outputs_dir = outputs->add_option("-o,--output", output_dir, "output directory, as for compile (default: generated)");
    auto* report = app.add_subcommand("report", "Print the derived model");
    report->add_option("spec", specs, "actuator spec (YAML)")->required()->expected(1);
    report->add_flag("--json", as_json, "one JSON object on stdout");
    auto* html_option = report->add_option("--html", html_dir, "write a design report page to DIR/index.html");
    std::string fem_dir;
    ambc::fem::FemOptions fem_options;
    bool fem_no_convergence = false;
    auto* fem = app.add_subcommand("fem", "Check the circuit model against a 2-D finite-element solution of the spec's geometry "
                                          "(gmsh and GetDP)");
    fem->add_option("spec", specs, "actuator spec (YAML) with a geometry: block")->required()->expected(1);
    auto* fem_output = fem->add_option("-o,--output", fem_dir,
                                       "write fem.json, fem_forces.svg and the nominal model's .geo/.pro to DIR "
                                       "(default: <name>_fem); a file there of those names that ambc did not write is refused");
    fem->add_option("--mesh", fem_options.mesh, "element size in the air gap, in units of the gap (default 0.25)")
        ->check(finite_in(0.01, 2.0));
    fem->add_option("--displacement", fem_options.displacement, "rotor displacement of the displaced points, in units of the gap "
                                                                "(default 0.1)")
        ->check(finite_in(0.001, 0.2));
    fem->add_option("--time-limit", fem_options.time_limit, "seconds one gmsh or GetDP run may take before it is stopped "
                                                            "(default 600)")
        ->check(finite_in(1, 86400));
    fem->add_option("-j,--jobs", fem_options.parallel, "solver processes at once (default 2)")->check(CLI::Range(1, 64));
    fem->add_flag("--small", fem_options.small, "three operating points only (nominal bias, control, displaced)");
    fem->add_flag("--no-convergence", fem_no_convergence, "skip the solve at half the mesh size");
    std::string help_topic;
    auto* help = app.add_subcommand("help", "Show this help, or a command's");
    help->add_option("command", help_topic, "a command");
    for (auto* sub : {check, compile, outputs, report, fem, help}) sub->fallthrough();

    if (argc <= 1) {
        std::fputs(app.help().c_str(), stderr);
        throw UsageError("no command given");
    }
    if (const std::string first = argv[1]; !first.empty() && first[0] != '-') {
        bool known = false;
        for (auto* sub : {check, compile, outputs, report, fem, help}) known = known || sub->get_name() == first;
        if (!known) throw UsageError("unknown command '" + first + "' (commands: check, compile, outputs, report, fem, help)");
    }
    app.parse(argc, argv);
    (void)output_option;
    (void)outputs_dir;
    html_given = html_option->count() > 0;

    if (help->parsed()) {
        if (help_topic.empty()) out.write(app.help());
        else {
            CLI::App* topic = nullptr;
            for (auto* sub : {check, compile, outputs, report, fem, help})
                if (sub->get_name() == help_topic) topic = sub;
            if (topic == nullptr) throw UsageError("no command '" + help_topic + "'; commands: check, compile, outputs, report, fem, help");
            out.write(topic->help());
        }
        out.finish();
        return exit_ok;
    }
    if (quiet && verbose) throw UsageError("--quiet and --verbose exclude each other");
    const Verbosity verbosity = quiet ? Verbosity::quiet : verbose ? Verbosity::verbose : Verbosity::normal;
    if (compile->parsed() || outputs->parsed()) require_directory_name(output_dir, "-o");
    if (html_given) require_directory_name(html_dir, "--html");
    if (fem->parsed() && fem_output->count() > 0) require_directory_name(fem_dir, "-o");

    std::optional<StderrProgress> shown;
    if (verbosity != Verbosity::quiet) shown.emplace(verbosity == Verbosity::verbose, std::chrono::seconds(1));
    ambc::Progress* progress = shown ? &*shown : nullptr;

    const std::vector<ambc::ir::Actuator> actuators = read_specs(specs, progress);
    // Warnings (file:line:col: warning: ...) come with every command, check included.
    for (const auto& a : actuators)
        for (const auto& warning : a.warnings) std::cerr << warning.str() << "\n";
    if (compile->parsed() || outputs->parsed()) refuse_shared_names(specs, actuators);

    if (outputs->parsed()) {
        for (const auto& a : actuators)
            for (const auto& file : ambc::emit::output_files(a)) out.write(shown_path(output_dir, file) + "\n");
        out.finish();
        return exit_ok;
    }
    if (check->parsed()) {
        for (const auto& a : actuators) {
            std::vector<ambc::Diagnostic> warnings;
            const auto model = ambc::check_actuator(a, progress, &warnings);
            for (const auto& warning : warnings) std::cerr << warning.str() << "\n";
            if (verbosity != Verbosity::quiet)
                out.write(fmt::format("{}: ok: {}, {}\n", a.spec_file, counts_text(model), counted(model.dof_count, "dof")));
        }
        out.finish();
        return exit_ok;
    }

    // Where the output goes is checked before the solving, which takes long:
    // a wrong -o, or a file ambc may not replace, fails at once.
    const auto fem_folder = [&] {
        return fem_dir.empty() ? fs::path(actuators.front().name + "_fem") : fs::path(fem_dir);
    };
    if (compile->parsed()) ambc::emit::check_output_directory(output_dir);
    if (html_given) {
        ambc::emit::check_output_directory(html_dir);
        ambc::emit::check_replaceable(fs::path(html_dir) / "index.html");
    }
    if (fem->parsed()) {
        ambc::emit::check_output_directory(fem_folder());
        for (const auto& [file, style] : fem_outputs()) ambc::emit::check_replaceable(fem_folder() / file);
    }

    // Compile every spec before writing anything: one bad spec leaves no output.
    std::vector<ambc::Compilation> compilations;
    for (const auto& a : actuators) compilations.push_back(ambc::compile_actuator(a, progress));
    for (const auto& c : compilations)
        for (const auto& warning : c.warnings) std::cerr << warning.str() << "\n";
    // What solving found that a designer must hear (file:line:col: warning: ...).
    if (compile->parsed() || report->parsed())
        for (const auto& c : compilations)
            if (c.power_optimal)
                for (const auto& warning : ambc::emit::power_optimal_warnings(c.model, *c.power_optimal))
                    std::cerr << warning.str() << "\n";

    if (fem->parsed()) {
        const auto& c = compilations.front();
        fem_options.convergence = !fem_no_convergence;
        const auto result = ambc::fem::run_fem_check(c, fem_options, progress);
        const fs::path dir = fem_folder();
        const auto write = [&](const std::string& file, const std::string& text) {
            for (const auto& [name, style] : fem_outputs())
                if (name == file) ambc::emit::write_owned_file(dir / file, text, style);
        };
        write("fem.json", ambc::fem::fem_json(result).dump(2) + "\n");
        if (!result.points.empty()) {
            const auto& nominal_point = result.points.front().point;
            write("model.geo", ambc::fem::geo_file(result.section, nominal_point, ambc::fem::MeshOptions{fem_options.mesh}));
            write("model.pro", ambc::fem::pro_file(result.section, nominal_point, result.iron.relative));
            write("fem_forces.svg", ambc::emit::plot_svg(ambc::fem::fem_plot(result)) + "\n");
        }
        out.write(ambc::fem::fem_table(result));
        out.finish();  // the table before the note on stderr, which would otherwise land inside it on a terminal
        if (verbosity != Verbosity::quiet) std::fprintf(stderr, "wrote %s\n", (dir / "fem.json").lexically_normal().c_str());
        return exit_ok;
    }
    if (report->parsed()) {
        const auto& c = compilations.front();
        const auto report_json = ambc::report_json(c);
        if (html_given) {
            const fs::path page = fs::path(html_dir) / "index.html";
            ambc::emit::write_owned_file(page, ambc::emit::html_report(report_json), ambc::emit::Fingerprint::markup_comment);
            if (verbosity != Verbosity::quiet) std::fprintf(stderr, "wrote %s\n", page.lexically_normal().c_str());
        }
        if (as_json) out.write(report_json.dump(2) + "\n");
        else if (!html_given)
            out.write(ambc::emit::text_report(c.model, c.nominal) +
                      (c.linearization ? ambc::emit::linearization_text(c.model, *c.linearization) : std::string()) +
                      (c.power_optimal ? ambc::emit::power_optimal_text(c.model, *c.power_optimal) : std::string()) +
                      (c.electrical ? ambc::emit::dynamics_text(c.model, *c.electrical) : std::string()));
        out.finish();
        return exit_ok;
    }

    std::vector<ambc::emit::GeneratedFile> files;
    for (const auto& c : compilations) {
        auto generated = ambc::generate_files(c, progress);
        files.insert(files.end(), generated.begin(), generated.end());
    }
    const auto replaced = ambc::emit::replace_output_sets(output_dir, files);
    for (std::size_t s = 0; s < replaced.size(); ++s) {
        const auto& r = replaced[s];
        const auto& name = compilations[s].model.actuator.name;
        for (const auto& gone : r.removed)
            std::fprintf(stderr, "ambc: warning: removed %s, which %s no longer produces\n",
                         shown_path(output_dir, name + "/" + gone).c_str(), compilations[s].model.actuator.spec_file.c_str());
        for (const auto& kept : r.kept)
            std::fprintf(stderr, "ambc: warning: left %s, a staging folder of ambc's, where it is: it holds something ambc "
                         "did not write\n", kept.lexically_normal().c_str());
    }
    if (verbosity != Verbosity::quiet) {
        std::size_t next = 0;
        for (std::size_t s = 0; s < compilations.size(); ++s) {
            const auto& c = compilations[s];
            std::string dof_names;
            for (const auto& d : c.model.actuator.dofs) dof_names += (dof_names.empty() ? "" : ", ") + d.name;
            out.write(fmt::format("{}: {}, dofs {}\n", c.model.actuator.name, counts_text(c.model), dof_names));
            const auto& r = replaced[s];
            for (; next < files.size() && fs::path(files[next].relative_path).begin()->string() == c.model.actuator.name; ++next) {
                const std::string file_name = fs::path(files[next].relative_path).filename().string();
                const bool kept = std::find(r.unchanged.begin(), r.unchanged.end(), file_name) != r.unchanged.end();
                out.write(fmt::format("  {} {} ({} bytes)\n", kept ? "unchanged" : "wrote", shown_path(output_dir, files[next].relative_path),
                                      files[next].content.size()));
            }
        }
    }
    out.finish();
    return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
    // Before any thread starts (interruption.hpp): Ctrl-C and kill leave no temporaries.
    ambc::interruption::install();
    CLI::App app{"ambc: compiles an active magnetic bearing actuator spec into a fixed-size C++ force model"};
    try {
        return run(app, argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11's own codes (106, 109, ...) mean nothing to a caller: usage is 64.
        std::ostringstream help_text, error_text;
        const int code = app.exit(e, help_text, error_text);
        if (code == 0) {
            try {
                out.write(help_text.str());
                out.finish();
            } catch (const std::exception& write_error) {
                std::fprintf(stderr, "ambc: error: %s\n", write_error.what());
                return exit_io;
            }
            return exit_ok;
        }
        std::fprintf(stderr, "ambc: error: %s\nRun with --help for more information.\n", e.what());
        return exit_usage;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "ambc: error: %s\nRun with --help for more information.\n", e.what());
        return exit_usage;
    } catch (const ambc::SpecFileError& e) {
        for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
        return exit_io;
    } catch (const ambc::SpecError& e) {
        for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
        return exit_bad_spec;
    } catch (const std::logic_error& e) {
        std::fprintf(stderr, "ambc: internal error: %s (please report it)\n", e.what());
        return exit_io;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ambc: error: %s\n", e.what());
        return exit_io;
    }
}
