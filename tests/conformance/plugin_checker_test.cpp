// The kit on real plugin libraries: the build's policies pass every check; the broken test
// policies fail exactly the check of their fault; the load, ABI and unique-name checks.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "conformance_test_paths.h"
#include "vilog/conformance/library_checks.h"
#include "vilog/conformance/plugin_checker.h"

namespace vilog::conformance {
namespace {

namespace fs = std::filesystem;
using test::brokenPlugin;
using test::realPlugin;

// Only the given folder is scanned for duplicate names (the tests' own plugins are not on the
// default search path, the build's are).
CheckPluginOptions optionsWithPath(const fs::path& dir) {
  CheckPluginOptions options;
  options.search_path = {dir};
  return options;
}

void expectAllPass(const PluginCheck& check) {
  ASSERT_TRUE(check.loaded) << check.report.format();
  EXPECT_TRUE(check.report.allPassed()) << check.report.format();
  EXPECT_EQ(check.report.count(Outcome::kFail), 0u);
}

TEST(PluginChecker, Chi2PassesEveryCheck) {
  CheckPluginOptions strict;
  strict.configure_must_check_values = true;  // chi2 re-checks its values in configure() too
  const PluginCheck check = checkPlugin(realPlugin("chi2"), strict);
  expectAllPass(check);
  ASSERT_TRUE(check.info);
  EXPECT_EQ(check.info->name, "chi2");
  for (const char* name :
       {"library.load", "library.abi_record", "library.identity", "library.unload",
        "library.unique_name", "parameters.example", "parameters.unknown_key",
        "parameters.wrong_type", "parameters.out_of_range", "parameters.configure_checks_values",
        "policy.decides", "policy.deterministic", "policy.order_independent",
        "policy.keeps_imu_and_prior", "policy.removes_existing", "policy.degraded_pairs_exist",
        "policy.non_finite_residuals", "policy.empty_window"}) {
    EXPECT_EQ(check.report.outcomeOf(name), Outcome::kPass) << name << "\n" << check.report.format();
  }
  // chi2 actually removes something on the generated windows (the checks are not vacuous).
  EXPECT_EQ(check.report.find("policy.decides")->message.find(": 0 removals"), std::string::npos);
}

TEST(PluginChecker, KeepAllPassesEveryCheck) {
  const PluginCheck check = checkPlugin(realPlugin("keep_all"));
  expectAllPass(check);
  // No parameters: only the unknown-key case exists.
  EXPECT_EQ(check.report.outcomeOf("parameters.unknown_key"), Outcome::kPass);
  EXPECT_EQ(check.report.outcomeOf("parameters.out_of_range"), Outcome::kSkip);
}

TEST(PluginChecker, SchedulePassesEveryCheck) {
  const PluginCheck check = checkPlugin(realPlugin("schedule"));
  expectAllPass(check);
  // The list of intervals is recursed into: its items' required keys and the choices.
  EXPECT_EQ(check.report.outcomeOf("parameters.missing"), Outcome::kPass) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("parameters.not_a_choice"), Outcome::kPass);
}

TEST(PluginChecker, CorrectTestPolicyPasses) {
  expectAllPass(checkPlugin(brokenPlugin("good"), optionsWithPath(brokenPlugin("good").parent_path())));
}

TEST(PluginChecker, PolicyRemovingImuFactorsFails) {
  const PluginCheck check =
      checkPlugin(brokenPlugin("removes_imu"), optionsWithPath(brokenPlugin("good").parent_path()));
  ASSERT_TRUE(check.loaded);
  EXPECT_EQ(check.report.outcomeOf("policy.keeps_imu_and_prior"), Outcome::kFail)
      << check.report.format();
  EXPECT_NE(check.report.find("policy.keeps_imu_and_prior")->message.find("modality I"),
            std::string::npos);
  EXPECT_EQ(check.report.outcomeOf("policy.deterministic"), Outcome::kPass);
  EXPECT_FALSE(check.report.allPassed());
}

TEST(PluginChecker, NondeterministicPolicyFails) {
  const PluginCheck check = checkPlugin(brokenPlugin("nondeterministic"),
                                        optionsWithPath(brokenPlugin("good").parent_path()));
  EXPECT_EQ(check.report.outcomeOf("policy.deterministic"), Outcome::kFail) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("policy.keeps_imu_and_prior"), Outcome::kPass);
}

TEST(PluginChecker, ConfigureAcceptingOutOfRangeValuesFails) {
  CheckPluginOptions strict = optionsWithPath(brokenPlugin("good").parent_path());
  strict.configure_must_check_values = true;
  const PluginCheck check = checkPlugin(brokenPlugin("lax_configure"), strict);
  const CheckResult* result = check.report.find("parameters.configure_checks_values");
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->outcome, Outcome::kFail) << check.report.format();
  EXPECT_NE(result->message.find("policy.gain"), std::string::npos) << result->message;
  // Through the kernel's validation the value is refused anyway.
  EXPECT_EQ(check.report.outcomeOf("parameters.out_of_range"), Outcome::kPass);
  // Without the strict check the plugin conforms.
  CheckPluginOptions lenient = optionsWithPath(brokenPlugin("good").parent_path());
  lenient.configure_must_check_values = false;
  EXPECT_TRUE(checkPlugin(brokenPlugin("lax_configure"), lenient).report.allPassed());
}

TEST(PluginChecker, DuplicateNameOnTheSearchPathFails) {
  const fs::path dir = fs::temp_directory_path() / ("vilog_conformance_dup_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(brokenPlugin("good"), dir / "libanother_copy.so", fs::copy_options::overwrite_existing);
  const PluginCheck check = checkPlugin(brokenPlugin("good"), optionsWithPath(dir));
  const CheckResult* result = check.report.find("library.unique_name");
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->outcome, Outcome::kFail);
  EXPECT_NE(result->message.find("libanother_copy.so"), std::string::npos) << result->message;
  fs::remove_all(dir);
}

TEST(PluginChecker, LibraryIsUnloadedAfterTheChecks) {
  const fs::path file = brokenPlugin("good");
  ASSERT_FALSE(isLibraryLoaded(file));
  const PluginCheck check = checkPlugin(file, optionsWithPath(file.parent_path()));
  EXPECT_EQ(check.report.outcomeOf("library.unload"), Outcome::kPass) << check.report.format();
  EXPECT_FALSE(isLibraryLoaded(file));
}

TEST(PluginChecker, UnloadableFileIsNotLoaded) {
  const fs::path file = fs::temp_directory_path() / ("vilog_conformance_garbage_" + std::to_string(::getpid()) + ".so");
  std::ofstream(file) << "not a shared library\n";
  const PluginCheck check = checkPlugin(file, optionsWithPath(file.parent_path() / "none"));
  EXPECT_FALSE(check.loaded);
  ASSERT_NE(check.report.find("library.load"), nullptr);
  EXPECT_EQ(check.report.outcomeOf("library.load"), Outcome::kFail);
  EXPECT_NE(check.report.find("library.load")->message.find(file.string()), std::string::npos);
  fs::remove(file);

  const PluginCheck missing = checkPlugin("/nonexistent/libvilog_plugin_x.so");
  EXPECT_FALSE(missing.loaded);
}

}  // namespace
}  // namespace vilog::conformance
