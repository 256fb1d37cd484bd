// Linked into every GoogleTest binary: after gtest's own summary, one line per skipped test with
// its reason ("SKIP: Suite.Name: reason"), so that the last line of a skipped CTest test says why.
#include <gtest/gtest.h>

#include <iostream>

namespace {

class SkipReasons : public ::testing::EmptyTestEventListener {
  // Ends are reported to the listeners in reverse order, but the program's end comes after every
  // listener's end of the iteration (where gtest prints its summary).
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    for (int i = 0; i < unit.total_test_suite_count(); ++i) {
      const ::testing::TestSuite& suite = *unit.GetTestSuite(i);
      for (int j = 0; j < suite.total_test_count(); ++j) {
        const ::testing::TestInfo& test = *suite.GetTestInfo(j);
        if (!test.result()->Skipped()) continue;
        std::string reason = "no reason given";
        for (int k = 0; k < test.result()->total_part_count(); ++k) {
          const ::testing::TestPartResult& part = test.result()->GetTestPartResult(k);
          if (part.skipped() && part.message()[0] != '\0') reason = part.message();
        }
        std::cout << "SKIP: " << suite.name() << "." << test.name() << ": " << reason << std::endl;
      }
    }
  }
};

const bool registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new SkipReasons);
  return true;
}();

}  // namespace
