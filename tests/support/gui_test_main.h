/// @brief Fixture for GUI tests that fails a test when VTK reports an error during it.
#pragma once

#include "widgets/view/vtk_message_log.h"

#include <gtest/gtest.h>

namespace pomeseg::test {

/// The process-wide VTK message capture installed by the GUI test main.
[[nodiscard]] const widgets::VtkMessageLog& vtkMessages();

class VtkCleanTest : public testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

 private:
  int errorsBefore_ = 0;
};

/// A VtkCleanTest whose QSettings start and end empty (windows restore and save their settings).
class WindowTest : public VtkCleanTest {
 protected:
  void SetUp() override;
  void TearDown() override;
};

}  // namespace pomeseg::test
