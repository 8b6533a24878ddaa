#include "saviour/launch/substitution.h"

#include <gtest/gtest.h>

namespace saviour::launch {
namespace {

class SubstitutionTest : public ::testing::Test {
 protected:
  SubstitutionTest() {
    context_.arguments = &arguments_;
    context_.dir = "/missions";
    context_.getenv = [](const std::string& name) -> std::optional<std::string> {
      if (name == "HOME") return std::string("/home/op");
      return std::nullopt;
    };
  }
  std::string Expand(const std::string& text) {
    Result<std::string> result = Substitute(text, context_);
    EXPECT_TRUE(result.ok()) << result.status().message();
    return result.ok() ? result.value() : "";
  }
  std::string ErrorOf(const std::string& text) {
    Result<std::string> result = Substitute(text, context_);
    EXPECT_FALSE(result.ok()) << "expanded to " << (result.ok() ? result.value() : "");
    return result.status().message();
  }

  std::map<std::string, std::string> arguments_{{"robots", "3"}, {"base", "10"}, {"w", "office"}};
  SubstitutionContext context_;
};

TEST_F(SubstitutionTest, ExpandsArgumentsEnvironmentAndDirectory) {
  EXPECT_EQ(Expand("$(dir)/worlds/$(arg w).yaml"), "/missions/worlds/office.yaml");
  EXPECT_EQ(Expand("$(env HOME)/x"), "/home/op/x");
  EXPECT_EQ(Expand("$(env UNSET_VARIABLE fallback)"), "fallback");
  EXPECT_EQ(Expand("plain text"), "plain text");
  EXPECT_EQ(Expand("cost $$5"), "cost $5");
}

TEST_F(SubstitutionTest, NestsAndEvaluatesIntegerArithmetic) {
  context_.robot = "robot2";
  context_.index = 2;
  EXPECT_EQ(Expand("$(eval $(arg base) + $(index))"), "12");
  EXPECT_EQ(Expand("$(eval ($(arg robots) + 1) * 2 - 7 / 2 % 2)"), "7");
  EXPECT_EQ(Expand("/$(robot)/scan"), "/robot2/scan");
  EXPECT_EQ(Expand("$(eval -3 + 5)"), "2");
  arguments_["start_robot2"] = "1.2 15.6 0.5";
  EXPECT_EQ(Expand("$(word 2 $(arg start_$(robot)))"), "15.6");
  EXPECT_EQ(Expand("$(word 3 $(arg start_$(robot)))"), "0.5");
}

TEST_F(SubstitutionTest, ErrorsNameTheSubstitution) {
  EXPECT_NE(ErrorOf("$(arg nope)").find("no launch argument 'nope'"), std::string::npos);
  EXPECT_NE(ErrorOf("$(env UNSET_VARIABLE)").find("UNSET_VARIABLE is not set"), std::string::npos);
  EXPECT_NE(ErrorOf("$(robot)").find("only valid inside 'robot_template:'"), std::string::npos);
  EXPECT_NE(ErrorOf("$(frobnicate x)").find("unknown substitution 'frobnicate'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("$(arg robots").find("unclosed"), std::string::npos);
  EXPECT_NE(ErrorOf("$(eval 1 / 0)").find("division by zero"), std::string::npos);
  EXPECT_NE(ErrorOf("$(eval 1 +)").find("expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf("$(eval 2 x)").find("unexpected"), std::string::npos);
  EXPECT_NE(ErrorOf("$(word 4 a b c)").find("fewer than 4 words"), std::string::npos);
  EXPECT_NE(ErrorOf("$(word zero a)").find("expected $(word N TEXT)"), std::string::npos);
}

}  // namespace
}  // namespace saviour::launch
