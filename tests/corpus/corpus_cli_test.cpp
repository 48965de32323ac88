// Corpus rows of the command line (tools/crowdik.cpp, as tests/cli/refusals.sh): each bad
// command must fail with an exit status (no signal) and a sentence naming the bad part; the
// valid extremes run. Every row stops before a humanoid kernel is built (30-60 s on lavapipe).
#include "corpus.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace crowdik::corpus {

namespace {

struct CliRow {
  std::string name;
  std::vector<std::string> args;
  Outcome outcome;    // kRefused: a failure that names the input; kSolved: exit status 0
  std::string names;  // what the output must contain
  const char* fixme = nullptr;
};

// Runs crowdik with `args` (each quoted for the shell), stdout and stderr together.
std::string Run(const std::vector<std::string>& args, int& status) {
  std::string command = "'" CROWDIK_CLI "'";
  for (const std::string& arg : args) command += " '" + arg + "'";
  command += " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  for (std::size_t n; pipe && (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    output.append(buffer.data(), n);
  status = pipe ? pclose(pipe) : -1;
  return output;
}

std::string Check(const CliRow& row) {
  Report report;
  int status = 0;
  const std::string output = Run(row.args, status);
  if (status == -1 || !WIFEXITED(status))
    return "crowdik did not exit by itself (status " + std::to_string(status) + "): " + output;
  const int code = WEXITSTATUS(status);
  if (row.outcome == Outcome::kRefused && (code == 0 || code >= 128))
    report.Add("exit status ", code, ", a failure below 128 expected: ", output);
  if (row.outcome == Outcome::kSolved && code != 0) report.Add("exit status ", code, ": ", output);
  if (output.find(row.names) == std::string::npos)
    report.Add("the output does not name '", row.names, "': ", output);
  return report.text();
}

// The table of this category's rows, one entry each: as long as the category has cases.
std::vector<CliRow> Rows() {
  constexpr Outcome kRefused = Outcome::kRefused, kSolved = Outcome::kSolved;
  return {
      {"cli.no_command", {}, kRefused, "A subcommand is required"},
      {"cli.unknown_command",
       {"foo"},
       kRefused,
       "unknown command 'foo' (commands: devices, chains, picture, crowd, run, inspect)"},
      {"cli.unknown_option",
       {"chains", "--bogus"},
       kRefused,
       "The following argument was not expected: --bogus"},
      {"cli.devices.extra_argument",
       {"devices", "extra"},
       kRefused,
       "The following argument was not expected: extra"},
      {"cli.chains.count.zero",
       {"chains", "--count", "0"},
       kRefused,
       "--count: Value 0 not in range 1 to 16777216"},
      {"cli.chains.count.past_max",
       {"chains", "--count", "16777217"},
       kRefused,
       "--count: Value 16777217 not in range"},
      {"cli.chains.count.4294967296",
       {"chains", "--count", "4294967296"},
       kRefused,
       "--count: Value 4294967296 not in range"},
      {"cli.chains.count.not_a_number",
       {"chains", "--count", "abc"},
       kRefused,
       "--count: Value abc"},
      {"cli.chains.count.no_value", {"chains", "--count"}, kRefused, "--count"},
      {"cli.chains.seed.negative",
       {"chains", "--seed", "-1"},
       kRefused,
       "--seed: must not be negative"},
      {"cli.chains.seed.2_to_the_64",
       {"chains", "--count", "10", "--seed", "18446744073709551616"},
       kRefused,
       "--seed: must be a whole number from 0 to 18446744073709551615"},
      {"cli.chains.max_joints.1",
       {"chains", "--max-joints", "1"},
       kRefused,
       "--max-joints: Value 1 not in range 2 to 64"},
      {"cli.chains.max_joints.65",
       {"chains", "--max-joints", "65"},
       kRefused,
       "--max-joints: Value 65 not in range 2 to 64"},
      {"cli.chains.threads.negative",
       {"chains", "--threads", "-1"},
       kRefused,
       "Could not convert: --threads = -1"},
      {"cli.chains.device.no_such",
       {"chains", "--device", "no-such-device"},
       kRefused,
       "no Vulkan device with a compute queue matches name 'no-such-device'"},
      {"cli.chains.device_index.99",
       {"chains", "--device-index", "99"},
       kRefused,
       "no Vulkan device with a compute queue matches index 99"},
      {"cli.chains.device_index.2147483648",
       {"chains", "--device-index", "2147483648"},
       kRefused,
       "Could not convert: --device-index = 2147483648"},
      {"cli.crowd.device_index.negative",
       {"crowd", "--device-index", "-5"},
       kRefused,
       "--device-index: must not be negative"},
      {"cli.crowd.count.zero",
       {"crowd", "--count", "0"},
       kRefused,
       "--count: Value 0 not in range 1 to 4194304"},
      {"cli.crowd.frames.zero",
       {"crowd", "--frames", "0"},
       kRefused,
       "--frames: Value 0 not in range 1 to 1048576"},
      {"cli.crowd.seed.negative",
       {"crowd", "--seed", "-3"},
       kRefused,
       "--seed: must not be negative"},
      {"cli.crowd.sample.negative",
       {"crowd", "--sample", "-1"},
       kRefused,
       "Could not convert: --sample = -1"},
      {"cli.crowd.device.no_such",
       {"crowd", "--device", "no-such-device"},
       kRefused,
       "no Vulkan device with a compute queue matches name 'no-such-device'"},
      {"cli.run.no_scene", {"run"}, kRefused, "scene is required"},
      {"cli.run.missing_scene",
       {"run", "/nonexistent/scene.json"},
       kRefused,
       "cannot read /nonexistent/scene.json"},
      {"cli.run.bad_scene",
       {"run", CROWDIK_CORPUS_DATA "/not_json.txt"},
       kRefused,
       "not_json.txt: scene JSON: [json.exception.parse_error"},
      {"cli.run.backend.unknown",
       {"run", CROWDIK_SCENE_DIR "/hills.json", "--backend", "metal"},
       kRefused,
       "--backend: metal not in {vulkan,cpu}"},
      {"cli.run.count.zero",
       {"run", CROWDIK_SCENE_DIR "/hills.json", "--count", "0"},
       kRefused,
       "--count: Value 0 not in range 1 to 4194304"},
      {"cli.run.device.no_such",
       {"run", CROWDIK_SCENE_DIR "/hills.json", "--device", "no-such-device"},
       kRefused,
       "no Vulkan device with a compute queue matches name 'no-such-device'"},
      {"cli.run.out_dir.unwritable",
       {"run", CROWDIK_SCENE_DIR "/hills.json", "--backend", "cpu", "--out-dir", "/proc/crowdik"},
       kRefused,
       "cannot create the directory /proc/crowdik"},
      {"cli.picture.out.unwritable",
       {"picture", "--out", "/nonexistent/corpus/chains.svg"},
       kRefused,
       "cannot write /nonexistent/corpus/chains.svg"},
      {"cli.chains.count.1",
       {"chains", "--count", "1"},
       kSolved,
       "matched: 1 of 1 chains bit for bit"},
      {"cli.chains.max_joints.2",
       {"chains", "--count", "100", "--max-joints", "2"},
       kSolved,
       "matched: 100 of 100 chains bit for bit"},
  };
}

[[maybe_unused]] const bool kRegistered = [] {
  for (const CliRow& row : Rows())
    RegisterRow({row.name, "cli", row.outcome, row.fixme}, [row] { return Check(row); });
  return true;
}();

}  // namespace

}  // namespace crowdik::corpus
