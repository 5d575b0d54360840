// A console reporter that also keeps every run, so a benchmark binary can
// print, after the usual table, ratios between runs of the same invocation
// (the core against its peers, measured side by side).
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

class CapturingReporter : public benchmark::ConsoleReporter {
  public:
    /// Runs by name ("pairs/goal_core_sphere_tree_uniform/100000/iterations:3"), iterations only.
    std::map<std::string, Run> runs;

    void ReportRuns(const std::vector<Run> &report) override
    {
        for (const Run &r : report)
            if (r.run_type == Run::RT_Iteration && !r.error_occurred)
                runs[r.benchmark_name()] = r;
        ConsoleReporter::ReportRuns(report);
    }

    /// The run whose name starts with `prefix`, or nullptr.
    const Run *find(const std::string &prefix) const
    {
        for (const auto &kv : runs)
            if (kv.first.rfind(prefix, 0) == 0)
                return &kv.second;
        return nullptr;
    }

    static double counter(const Run &r, const char *name)
    {
        const auto it = r.counters.find(name);
        return it == r.counters.end() ? 0.0 : it->second.value;
    }
};

/// Initialise, run with the capturing reporter, hand the runs to `summary`, shut down.
template <typename Summary> int run_and_summarise(int argc, char **argv, Summary summary)
{
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    CapturingReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    summary(reporter);
    benchmark::Shutdown();
    return 0;
}
