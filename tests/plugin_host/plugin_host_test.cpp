#include "plugin_host/plugin_host.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "plugin_host/plugin_call.h"
#include "test_plugins.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog::kernel {
namespace {
namespace fs = std::filesystem;
using test::isLoaded;
using test::testDupDir;
using test::testPlugin;
using test::testPluginDir;
using ::testing::HasSubstr;

std::vector<SearchDir> only(std::vector<fs::path> dirs) {
  std::vector<SearchDir> path;
  for (fs::path& d : dirs) path.push_back(SearchDir{std::move(d), SearchOrigin::kCommandLine});
  return path;
}

std::string reasonFor(const PluginHost& host, const fs::path& file) {
  for (const RefusedFile& r : host.refused()) {
    if (r.file == file) return r.reason;
  }
  return "<not refused>";
}

std::vector<std::string> names(const PluginHost& host) {
  std::vector<std::string> out;
  for (const PluginInfo& info : host.plugins()) out.push_back(info.name);
  return out;
}

TEST(PluginHost, ListsTheGoodPluginsAndRefusesEachFaultWithItsReason) {
  const PluginHost host(only({testPluginDir()}));
  // Sorted by file name: config_error, configure_throws, factory_throws, good, source.
  EXPECT_EQ(names(host), (std::vector<std::string>{"test_config_error", "test_configure_throws",
                                                   "test_factory_throws", "test_good",
                                                   "test_source"}));
  const PluginInfo* good = host.find("test_good");
  ASSERT_NE(good, nullptr);
  EXPECT_EQ(good->kind, PluginKind::kPolicy);
  EXPECT_EQ(good->version, "1.0.0");
  EXPECT_EQ(good->file, testPlugin("good"));
  ASSERT_NE(host.find("test_source"), nullptr);
  EXPECT_EQ(host.find("test_source")->kind, PluginKind::kSource);
  EXPECT_EQ(host.find("nope"), nullptr);

  EXPECT_EQ(host.refused().size(), 10u);
  EXPECT_THAT(reasonFor(host, testPlugin("abi_major")), HasSubstr("'abi_major'"));
  EXPECT_THAT(reasonFor(host, testPlugin("abi1")), HasSubstr("built against vilog SDK ABI 1.x"));
  EXPECT_THAT(reasonFor(host, testPlugin("abi_minor")), HasSubstr("'abi_minor'"));
  EXPECT_THAT(reasonFor(host, testPlugin("fingerprint")), HasSubstr("'sizeof_imu_sample'"));
  EXPECT_THAT(reasonFor(host, testPlugin("bad_magic")), HasSubstr("'magic'"));
  EXPECT_THAT(reasonFor(host, testPlugin("empty_name")), HasSubstr("'name'"));
  EXPECT_THAT(reasonFor(host, testPlugin("unknown_kind")), HasSubstr("'kind'"));
  EXPECT_THAT(reasonFor(host, testPlugin("no_descriptor")), HasSubstr("vilog_plugin_descriptor"));
  EXPECT_THAT(reasonFor(host, testPlugin("not_a_plugin")), HasSubstr("not a vilog plugin"));
  EXPECT_THAT(reasonFor(host, testPlugin("garbage")), HasSubstr("cannot be loaded"));

  ASSERT_EQ(host.searchPath().size(), 1u);
  EXPECT_TRUE(host.searchPath()[0].exists);
}

TEST(PluginHost, AMissingFolderIsReportedNotFatal) {
  const PluginHost host(only({testPluginDir() / "no_such_folder", testDupDir()}));
  ASSERT_EQ(host.searchPath().size(), 2u);
  EXPECT_FALSE(host.searchPath()[0].exists);
  EXPECT_TRUE(host.searchPath()[1].exists);
  EXPECT_EQ(names(host), std::vector<std::string>{"test_good"});
}

TEST(PluginHost, ADuplicateNameIsRefusedNamingBothFilesAndTheFirstWins) {
  const fs::path first = testPlugin("good");
  const fs::path second = testPlugin("good_dup", testDupDir());
  {
    const PluginHost host(only({testPluginDir(), testDupDir()}));
    ASSERT_NE(host.find("test_good"), nullptr);
    EXPECT_EQ(host.find("test_good")->version, "1.0.0");
    const std::string reason = reasonFor(host, second);
    EXPECT_THAT(reason, HasSubstr("duplicate plugin name 'test_good'"));
    EXPECT_THAT(reason, HasSubstr(first.string()));
    EXPECT_THAT(reason, HasSubstr(second.string()));
    EXPECT_FALSE(isLoaded(second));
  }
  {
    const PluginHost host(only({testDupDir(), testPluginDir()}));
    EXPECT_EQ(host.find("test_good")->version, "2.0.0");
    EXPECT_EQ(host.find("test_good")->file, second);
    EXPECT_THAT(reasonFor(host, first), HasSubstr(second.string()));
  }
}

TEST(PluginHost, TheSameFolderTwiceIsScannedOnce) {
  const PluginHost host(only({testDupDir(), testDupDir() / "." / ""}));
  EXPECT_EQ(names(host), std::vector<std::string>{"test_good"});
  EXPECT_TRUE(host.refused().empty());
}

// The search order end to end: the config's plugin_paths (relative to the config's folder)
// come before VILOG_PLUGIN_PATH.
TEST(PluginHost, ConfigPluginPathsComeBeforeTheEnvironment) {
  const fs::path config_dir = testDupDir().parent_path();
  const std::string env = testPluginDir().string();
  {
    const PluginHost host(pluginSearchPath({testDupDir().filename().string()}, config_dir,
                                           SearchOrigin::kConfig, env.c_str()));
    ASSERT_GE(host.searchPath().size(), 2u);
    EXPECT_EQ(host.searchPath()[0].dir.origin, SearchOrigin::kConfig);
    EXPECT_EQ(host.searchPath()[1].dir.origin, SearchOrigin::kEnvironment);
    ASSERT_NE(host.find("test_good"), nullptr);
    EXPECT_EQ(host.find("test_good")->version, "2.0.0");  // plugins_dup, from plugin_paths
    EXPECT_NE(host.find("test_source"), nullptr);         // plugins, from the environment
  }
  {
    const PluginHost host(pluginSearchPath({}, config_dir, SearchOrigin::kConfig, env.c_str()));
    ASSERT_NE(host.find("test_good"), nullptr);
    EXPECT_EQ(host.find("test_good")->version, "1.0.0");
  }
}

TEST(PluginHost, CreatesByNameAndInterface) {
  const PluginHost host(only({testPluginDir()}));
  const std::shared_ptr<ElasticPolicy> policy = host.create<ElasticPolicy>("test_good");
  ASSERT_NE(policy, nullptr);
  EXPECT_EQ(policy->exampleParameters(), "{ answer: 42 }");
  const std::shared_ptr<SourcePlugin> source =
      host.create<SourcePlugin>("test_source", PluginKind::kSource);
  ASSERT_NE(source, nullptr);
  Measurement m;
  EXPECT_FALSE(source->next(m));
  // Two instances of one plugin are two objects.
  EXPECT_NE(host.create<ElasticPolicy>("test_good"), policy);
}

TEST(PluginHost, AWrongKindNamesTheFileAndBothKinds) {
  const PluginHost host(only({testPluginDir()}));
  try {
    host.create<ElasticPolicy>("test_source");
    FAIL() << "a source was handed out as a policy";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.file(), testPlugin("source").string());
    EXPECT_THAT(e.what(), HasSubstr(testPlugin("source").string()));
    EXPECT_THAT(e.reason(), HasSubstr("is a source plugin"));
    EXPECT_THAT(e.reason(), HasSubstr("a policy plugin was asked for"));
  }
}

TEST(PluginHost, AnUnknownNameListsWhatWasFoundAndRelatedRefusals) {
  const PluginHost host(only({testPluginDir()}));
  try {
    host.create<ElasticPolicy>("chi2_typo");
    FAIL() << "an unknown name gave a plugin";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no plugin named 'chi2_typo'"));
    EXPECT_THAT(e.what(), HasSubstr(testPluginDir().string()));
    EXPECT_THAT(e.what(), HasSubstr("test_good"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("test_source")));  // not a policy
    EXPECT_TRUE(e.file().empty());
  }
  try {
    host.create<ElasticPolicy>("test_abi_major");
    FAIL() << "a refused plugin was handed out";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr("refused: " + testPlugin("abi_major").string()));
    EXPECT_THAT(e.what(), HasSubstr("'abi_major'"));
  }
  // A config naming a plugin built against SDK ABI 1 learns why it cannot have it.
  try {
    host.create<ElasticPolicy>("test_abi1");
    FAIL() << "an ABI 1 plugin was handed out";
  } catch (const PluginError& e) {
    EXPECT_THAT(e.what(), HasSubstr(testPlugin("abi1").string()));
    EXPECT_THAT(e.what(), HasSubstr("built against vilog SDK ABI 1.x"));
    EXPECT_THAT(e.what(), HasSubstr("rebuild the plugin against this SDK"));
  }
}

TEST(PluginHost, AFactoryThatThrowsIsAnErrorNotACrash) {
  const PluginHost host(only({testPluginDir()}));
  try {
    host.create<ElasticPolicy>("test_factory_throws");
    FAIL() << "the factory did not throw";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.file(), testPlugin("factory_throws").string());
    EXPECT_THAT(e.reason(), HasSubstr("cannot construct"));
  }
}

TEST(PluginHost, CallPluginTranslatesWhatConfigureThrows) {
  const PluginHost host(only({testPluginDir()}));
  PluginContext context;
  context.instance = "policy";
  context.config_path = "policy";
  {
    std::shared_ptr<ElasticPolicy> plugin = host.create<ElasticPolicy>("test_configure_throws");
    try {
      callPlugin("policy (test_configure_throws)", "configure()",
                 [&] { plugin->configure(YAML::Node(), context); });
      FAIL() << "configure() did not throw";
    } catch (const PluginCallError& e) {
      EXPECT_EQ(e.plugin(), "policy (test_configure_throws)");
      EXPECT_EQ(e.call(), "configure()");
      EXPECT_EQ(e.message(), "fault plugin: configure() refuses to work");
      EXPECT_THAT(e.what(), HasSubstr("policy (test_configure_throws)"));
    }
  }
  {
    std::shared_ptr<ElasticPolicy> plugin = host.create<ElasticPolicy>("test_config_error");
    try {
      callPlugin("policy", "configure()", [&] { plugin->configure(YAML::Node(), context); });
      FAIL() << "configure() did not throw";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.keyPath(), "policy.answer");
      EXPECT_EQ(e.expected(), "the answer is 42");
    }
  }
  // The good plugin configured through validateParameters: its threshold is used.
  {
    std::shared_ptr<ElasticPolicy> plugin = host.create<ElasticPolicy>("test_good");
    const YAML::Node params =
        validateParameters(YAML::Load("{threshold: 5.0}"), plugin->parameters(), "policy");
    callPlugin("policy", "configure()", [&] { plugin->configure(params, context); });
    FactorResidual f;
    f.d2 = 6.0;
    EXPECT_EQ(plugin->decide({f}, PolicyWindow{}).degraded.size(), 1u);
    EXPECT_THROW(validateParameters(YAML::Load("{threshold: -1}"), plugin->parameters(), "policy"),
                 ConfigError);
  }
  // A value passes through.
  const std::shared_ptr<ElasticPolicy> good = host.create<ElasticPolicy>("test_good");
  EXPECT_EQ(callPlugin("policy", "exampleParameters()", [&] { return good->exampleParameters(); }),
            "{ answer: 42 }");
}

TEST(PluginHost, KeepsAcceptedLibrariesLoadedAndUnloadsThemWithItself) {
  {
    const PluginHost host(only({testPluginDir()}));
    EXPECT_TRUE(isLoaded(testPlugin("good")));
    EXPECT_TRUE(isLoaded(testPlugin("source")));
    EXPECT_FALSE(isLoaded(testPlugin("abi_major")));
    EXPECT_FALSE(isLoaded(testPlugin("not_a_plugin")));
  }
  for (const char* suffix : {"good", "source", "factory_throws", "configure_throws"}) {
    EXPECT_FALSE(isLoaded(testPlugin(suffix))) << suffix;
  }
}

// An object made by a plugin outlives the host and every other handle on its library; the
// library is unloaded once the last object is released.
TEST(PluginHost, AnObjectKeepsItsLibraryLoadedAndTheLastOneUnloadsIt) {
  const fs::path file = testPlugin("good");
  std::shared_ptr<ElasticPolicy> policy;
  std::shared_ptr<Plugin> same_object;
  {
    auto host = std::make_unique<PluginHost>(only({testPluginDir()}));
    policy = host->create<ElasticPolicy>("test_good");
    same_object = policy;  // another shared_ptr type on the same control block
    host.reset();
  }
  ASSERT_TRUE(isLoaded(file));
  FactorResidual f;
  f.modality = 'G';
  f.keyframe = 3;
  f.d2 = 500.0;
  const PolicyDecision decision = policy->decide({f}, PolicyWindow{});  // plugin code still runs
  ASSERT_EQ(decision.degraded.size(), 1u);
  EXPECT_EQ(decision.degraded[0].modality, 'G');
  EXPECT_EQ(same_object->exampleParameters(), "{ answer: 42 }");

  policy.reset();
  EXPECT_TRUE(isLoaded(file));  // `same_object` still holds it
  std::weak_ptr<Plugin> weak = same_object;
  same_object.reset();
  EXPECT_TRUE(weak.expired());
  EXPECT_FALSE(isLoaded(file));  // unloaded although a weak_ptr still holds the control block
}

}  // namespace
}  // namespace vilog::kernel
