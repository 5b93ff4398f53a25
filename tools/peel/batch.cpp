// `peel batch`: many inputs, each reconstructed on its own into DIR/<name>.<ext>,
// several at once, the cores shared between the inputs and the engine's threads.
#include "batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "outputs.hpp"
#include "peel/io/atomic_file.hpp"
#include "peel/io/error.hpp"
#include "peel/io/gis.hpp"
#include "peel/io/read_points.hpp"
#include "peel/io/writers.hpp"
#include "peel/reconstruct.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace peel::cli {
namespace {

namespace fs = std::filesystem;

// What became of one input.
struct JobResult {
    std::string input, output;
    std::string status = "pending";  // ok, failed or skipped
    std::string message;
    Stats stats;
    double seconds = 0.0;
};

// How the cores are shared: inputs at once, and engine threads each.
struct Sharing {
    unsigned jobs = 1;
    unsigned threads = 1;
};

Sharing share_cores(const BatchArgs& args, std::size_t inputs) {
    const unsigned cores = args.job.engine.threads ? args.job.engine.threads : std::max(1u, std::thread::hardware_concurrency());
    Sharing s;
    s.jobs = args.jobs ? args.jobs : std::min<unsigned>(cores, static_cast<unsigned>(std::max<std::size_t>(inputs, 1)));
    s.jobs = std::max(1u, std::min<unsigned>(s.jobs, static_cast<unsigned>(std::max<std::size_t>(inputs, 1))));
    s.threads = std::max(1u, cores / s.jobs);
    return s;
}

// The extension of the outputs.
std::string output_extension(io::Format format, const std::string& format_name) {
    if (format == io::Format::ogr) return io::ogr_extension(io::ogr_driver(format, format_name));
    return std::string(io::format_name(format));
}

// DIR/<stem>.<ext> for every input; two inputs with one stem are a usage error.
std::vector<std::string> output_paths(const BatchArgs& args, const std::string& extension) {
    std::map<std::string, std::string> taken;
    std::vector<std::string> outputs;
    for (const std::string& input : args.job.inputs) {
        if (input == "-") throw UsageError("batch reads files; standard input (-) is for peel reconstruct");
        const std::string name = fs::path(input).stem().string() + "." + extension;
        if (const auto [at, fresh] = taken.emplace(name, input); !fresh)
            throw UsageError("the inputs " + at->second + " and " + input + " would both write " + name +
                             " in " + args.out_dir);
        outputs.push_back((fs::path(args.out_dir) / name).string());
    }
    return outputs;
}

// Reads, reconstructs and writes one input with `threads` threads; the result says how it went.
void run_job(const BatchArgs& args, io::Format format, const io::WriteOptions& writing, unsigned threads,
             JobResult& job) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
        if (args.skip_existing && fs::exists(job.output)) {
            job.status = "skipped";
            return;
        }
        ReconstructArgs one = args.job;
        one.inputs = {job.input};
        one.output = job.output;
        io::WriteOptions options = writing;
        carry_input_crs(one, format, options);
        Options engine = one.engine;
        engine.threads = threads;
        with_threads(threads, [&] {
            const std::vector<Point> points = io::read_points(one.inputs);
            const Reconstruction r = reconstruct(points, engine);
            io::write_result(job.output, format, points, r, options);
            job.stats = r.stats;
        });
        job.status = "ok";
    } catch (const std::bad_alloc&) {
        job.status = "failed";
        job.message = job.input + ": out of memory";
    } catch (const std::exception& e) {
        job.status = "failed";
        job.message = e.what();
    }
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// How many inputs ended with this status.
std::size_t count_status(const std::vector<JobResult>& results, std::string_view status) {
    return static_cast<std::size_t>(
        std::count_if(results.begin(), results.end(), [&](const JobResult& j) { return j.status == status; }));
}

// The batch report: totals, then every input's status, message, counts and seconds.
std::string batch_report(const std::vector<JobResult>& results, const Sharing& sharing, double seconds) {
    std::ostringstream out;
    out.precision(6);
    const auto count = [&](std::string_view status) { return count_status(results, status); };
    out << "{\n  \"command\": \"batch\",\n  \"inputs\": " << results.size() << ",\n  \"ok\": " << count("ok")
        << ",\n  \"skipped\": " << count("skipped") << ",\n  \"failed\": " << count("failed")
        << ",\n  \"jobs_at_once\": " << sharing.jobs << ",\n  \"threads_each\": " << sharing.threads
        << ",\n  \"seconds\": " << seconds << ",\n  \"runs\": [";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const JobResult& j = results[i];
        out << (i ? "," : "") << "\n    {\"input\": " << json_string(j.input) << ", \"output\": " << json_string(j.output)
            << ", \"status\": " << json_string(j.status);
        if (!j.message.empty()) out << ", \"message\": " << json_string(j.message);
        if (j.status == "ok")
            out << ", \"points\": " << j.stats.input.points << ", \"output_edges\": " << j.stats.edges.output
                << ", \"closed_curves\": " << j.stats.curves.closed << ", \"open_curves\": " << j.stats.curves.open
                << ", \"isolated_points\": " << j.stats.curves.isolated_points;
        out << ", \"seconds\": " << j.seconds << "}";
    }
    out << "\n  ]\n}\n";
    return out.str();
}

}  // namespace

int run_batch(const std::vector<std::string_view>& argv) {
    BatchArgs args = parse_batch(argv);
    const io::Format format = format_option(args.job.format);
    args.job.output = (fs::path(args.out_dir) / "check").string();
    const io::WriteOptions writing = write_options(args.job, format);
    const std::vector<std::string> outputs = output_paths(args, output_extension(format, args.job.format));
    std::error_code made;
    fs::create_directories(args.out_dir, made);
    if (!fs::is_directory(args.out_dir)) throw io::IoError(args.out_dir, 0, "cannot make the output folder");
    for (std::size_t i = 0; i < outputs.size(); ++i)
        if (const auto id = io::output_file_id(outputs[i]); id && io::input_file_id(args.job.inputs[i]) == id)
            throw UsageError("the output " + outputs[i] + " is the input " + args.job.inputs[i]);

    std::vector<JobResult> results(outputs.size());
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        results[i].input = args.job.inputs[i];
        results[i].output = outputs[i];
    }
    const Sharing sharing = share_cores(args, results.size());
    const bool show_progress = args.progress || (!args.quiet && ::isatty(STDERR_FILENO));
    ProgressLine progress(show_progress ? stderr : nullptr);
    std::mutex report_lock;
    std::atomic<std::size_t> next{0}, done{0};
    const auto t0 = std::chrono::steady_clock::now();
    progress.update(0.0);
    const auto worker = [&] {
        for (std::size_t i; (i = next++) < results.size();) {
            run_job(args, format, writing, sharing.threads, results[i]);
            const std::lock_guard<std::mutex> hold(report_lock);
            if (results[i].status == "failed")
                std::cerr << (show_progress ? "\n" : "") << "peel: " << results[i].message << "\n";
            progress.update(double(++done) / double(results.size()));
        }
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < sharing.jobs; ++k) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (!args.report.empty()) {
        io::AtomicFile report(args.report);
        report.write(batch_report(results, sharing, seconds));
        report.commit();
    }
    const auto count = [&](std::string_view status) { return count_status(results, status); };
    const auto failed = count("failed");
    if (!args.quiet)
        std::cerr << "peel: batch: " << results.size() << " inputs, " << count("ok") << " written, " << count("skipped")
                  << " skipped, " << failed << " failed; " << sharing.jobs << " at once on " << sharing.threads
                  << " threads each, " << seconds << " s\n";
    return failed ? 1 : 0;
}

}  // namespace peel::cli
