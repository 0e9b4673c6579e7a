#include "app/cli_args.h"

#include <gtest/gtest.h>

#include "core/errors.h"

namespace sa::app {
namespace {

TEST(CliArgs, ParsesOptionsFlagsRepeatsAndPositionals) {
  Args a({"in.bvh", "--fps", "30", "--mirror", "--set", "a=1", "--set=b=2", "out.bvh"},
         {{"fps"}, {"mirror", false}, {"set", true, true}}, {"IN", "OUT"}, "bvh convert");
  EXPECT_EQ(a.get("fps"), "30");
  EXPECT_TRUE(a.has("mirror"));
  EXPECT_EQ(a.all("set"), (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(a.positionals(), (std::vector<std::string>{"in.bvh", "out.bvh"}));
  EXPECT_EQ(a.get("missing", "dflt"), "dflt");
}

TEST(CliArgs, UsageErrors) {
  EXPECT_THROW(Args({"--nope"}, {}, {}, "x"), UsageError);
  EXPECT_THROW(Args({"--fps"}, {{"fps"}}, {}, "x"), UsageError);
  EXPECT_THROW(Args({"--fps", "1", "--fps", "2"}, {{"fps"}}, {}, "x"), UsageError);
  EXPECT_THROW(Args({"a", "b"}, {}, {"ONE"}, "x"), UsageError);
  Args ok({}, {{"config"}}, {}, "x");
  EXPECT_THROW(ok.require("config"), UsageError);
}

}  // namespace
}  // namespace sa::app
