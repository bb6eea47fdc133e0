#include "widgets/view/vtk_message_log.h"

#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <atomic>
#include <mutex>

namespace pomeseg::widgets {
namespace {

class ForwardingOutputWindow : public vtkOutputWindow {
 public:
  static ForwardingOutputWindow* New();
  vtkTypeMacro(ForwardingOutputWindow, vtkOutputWindow)

      void DisplayErrorText(const char* text) override {
    ++errors;
    {
      const std::lock_guard lock(mutex);
      lastError = text != nullptr ? text : "";
    }
    forward(VtkMessageLog::Level::Error, text);
  }
  void DisplayWarningText(const char* text) override {
    ++warnings;
    forward(VtkMessageLog::Level::Warning, text);
  }
  void DisplayGenericWarningText(const char* text) override { DisplayWarningText(text); }
  void DisplayText(const char* text) override { forward(VtkMessageLog::Level::Text, text); }
  void DisplayDebugText(const char* /*text*/) override {}

  VtkMessageLog::Sink sink;
  std::atomic<int> errors{0};
  std::atomic<int> warnings{0};
  std::mutex mutex;
  std::string lastError;

 private:
  void forward(VtkMessageLog::Level level, const char* text) {
    if (sink) {
      sink(level, text != nullptr ? text : "");
    }
  }
};
vtkStandardNewMacro(ForwardingOutputWindow);

vtkSmartPointer<ForwardingOutputWindow>& current() {
  static vtkSmartPointer<ForwardingOutputWindow> window;
  return window;
}

}  // namespace

VtkMessageLog::VtkMessageLog(Sink sink) {
  current() = vtkSmartPointer<ForwardingOutputWindow>::New();
  current()->sink = std::move(sink);
  vtkOutputWindow::SetInstance(current());
}

VtkMessageLog::~VtkMessageLog() {
  vtkOutputWindow::SetInstance(nullptr);
  current() = nullptr;
}

int VtkMessageLog::errors() const {
  return current()->errors;
}

int VtkMessageLog::warnings() const {
  return current()->warnings;
}

std::string VtkMessageLog::lastError() const {
  const std::lock_guard lock(current()->mutex);
  return current()->lastError;
}

}  // namespace pomeseg::widgets
