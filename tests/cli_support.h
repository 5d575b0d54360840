// The stepbench command run as a user runs it, for the CLI tests: a
// scratch directory per test, exit status, stdout and stderr captured.
#pragma once

#include <gtest/gtest.h>
#include <jansson.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace clitest {

struct Result {
    int status;
    std::string out, err;
};

inline std::string slurp(const fs::path &p)
{
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

inline std::string quote(const std::string &s)
{
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// A scratch directory per test, removed afterwards.
class Cli : public ::testing::Test {
  public:
    fs::path dir;
    void SetUp() override
    {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("stepbench_cli_" + std::string(info->name()) + "_" +
                                           std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }

    Result run(const std::vector<std::string> &args) { return run_program(STEPBENCH_BINARY, args); }

    // Any program, arguments quoted, `environment` (NAME=value ... or
    // "env -u NAME ...") before it, run from `cwd`.
    Result run_program(const std::string &program, const std::vector<std::string> &args,
                       const std::string &environment = "", const fs::path &cwd = {})
    {
        std::string cmd = (cwd.empty() ? "" : "cd " + quote(cwd.string()) + " && ") + environment + " " +
                          quote(program);
        for (const auto &a : args)
            cmd += " " + quote(a);
        const fs::path out = dir / ".stdout", err = dir / ".stderr";
        cmd += " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
        const int raw = std::system(cmd.c_str());
        Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw), slurp(out), slurp(err)};
        fs::remove(out);
        fs::remove(err);
        return r;
    }

    std::string write_scene(const std::string &name, const std::string &json)
    {
        const fs::path p = dir / name;
        std::ofstream(p) << json;
        return p.string();
    }

    // Files in the scratch directory other than the scenes we wrote.
    std::vector<std::string> leftovers(const std::string &except)
    {
        std::vector<std::string> found;
        for (const auto &e : fs::directory_iterator(dir))
            if (e.path().filename() != except)
                found.push_back(e.path().filename().string());
        return found;
    }

    // Command lines that must be refused: each with its exit status and
    // its whole stderr (one line), nothing on stdout, and no file at `out`.
    struct CommandRefusal {
        std::vector<std::string> args;
        int status;
        std::string err;
    };
    void expect_refusals(const std::vector<CommandRefusal> &cases, const fs::path &out)
    {
        for (const CommandRefusal &x : cases) {
            const Result r = run(x.args);
            EXPECT_EQ(r.status, x.status) << x.args[0] << " ... " << x.args.back();
            EXPECT_EQ(r.err, x.err);
            EXPECT_EQ(r.out, "");
            EXPECT_FALSE(fs::exists(out)) << x.args[0] << " ... " << x.args.back();
        }
    }

    // One bad scene: exact message (after "stepbench: FILE"), exit 1,
    // nothing written.
    void expect_rejected(const std::string &json, const std::string &message,
                         const std::vector<std::string> &extra = {})
    {
        const std::string scene = write_scene("bad.json", json);
        std::vector<std::string> args = {"simulate", scene, "--method", "rk4", "--dt", "0.1",
                                         "--out", (dir / "out.json").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const Result r = run(args);
        EXPECT_EQ(r.status, 1) << json;
        EXPECT_EQ(r.err, "stepbench: " + scene + message + "\n") << json;
        EXPECT_EQ(r.out, "");
        EXPECT_TRUE(leftovers("bad.json").empty()) << "output left behind for " << json;
    }
};

inline json_t *parse(const std::string &text)
{
    json_error_t e;
    json_t *j = json_loads(text.c_str(), 0, &e);
    EXPECT_NE(j, nullptr) << e.text << " in: " << text.substr(0, 200);
    return j;
}

// Every case line of a results file, parsed, by id (the caller decrefs).
inline std::map<std::string, json_t *> records_by_id(const fs::path &results)
{
    std::map<std::string, json_t *> by_id;
    std::istringstream in(slurp(results));
    std::string line;
    while (std::getline(in, line)) {
        json_t *j = parse(line);
        const char *id = j ? json_string_value(json_object_get(j, "case")) : nullptr;
        if (id)
            by_id[id] = j;
        else if (j)
            json_decref(j);
    }
    return by_id;
}

}  // namespace clitest
