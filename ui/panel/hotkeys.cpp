#include "ui/panel/hotkeys.h"

#include <algorithm>
#include <cctype>

namespace ctvdb::panel {
namespace {

struct KeyNameEntry {
  Key key;
  const char* name;
};

const std::vector<KeyNameEntry>& keyNames() {
  static const std::vector<KeyNameEntry> names = [] {
    std::vector<KeyNameEntry> v;
    v.push_back({Key::None, "None"});
    static const char* letters[] = {"A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M",
                                    "N", "O", "P", "Q", "R", "S", "T", "U", "V", "W", "X", "Y", "Z"};
    for (int i = 0; i < 26; ++i) v.push_back({static_cast<Key>(static_cast<int>(Key::A) + i), letters[i]});
    static const char* digits[] = {"0", "1", "2", "3", "4", "5", "6", "7", "8", "9"};
    for (int i = 0; i < 10; ++i) v.push_back({static_cast<Key>(static_cast<int>(Key::Num0) + i), digits[i]});
    static const char* fkeys[] = {"F1", "F2", "F3", "F4", "F5", "F6", "F7", "F8", "F9", "F10", "F11", "F12"};
    for (int i = 0; i < 12; ++i) v.push_back({static_cast<Key>(static_cast<int>(Key::F1) + i), fkeys[i]});
    v.insert(v.end(), {{Key::Delete, "Delete"}, {Key::Backspace, "Backspace"}, {Key::Escape, "Escape"},
                       {Key::Enter, "Enter"}, {Key::Tab, "Tab"}, {Key::Space, "Space"}, {Key::Left, "Left"},
                       {Key::Right, "Right"}, {Key::Up, "Up"}, {Key::Down, "Down"}, {Key::PageUp, "PageUp"},
                       {Key::PageDown, "PageDown"}, {Key::Home, "Home"}, {Key::End, "End"}, {Key::Plus, "Plus"},
                       {Key::Minus, "Minus"}});
    return v;
  }();
  return names;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* keyName(Key key) {
  for (const auto& e : keyNames())
    if (e.key == key) return e.name;
  return "?";
}

bool parseKey(const std::string& name, Key* key) {
  const std::string n = lower(name);
  if (n == "esc") {
    *key = Key::Escape;
    return true;
  }
  if (n == "del") {
    *key = Key::Delete;
    return true;
  }
  if (n == "return") {
    *key = Key::Enter;
    return true;
  }
  for (const auto& e : keyNames())
    if (e.key != Key::None && lower(e.name) == n) {
      *key = e.key;
      return true;
    }
  return false;
}

std::string chordName(Key key, Mods mods) {
  std::string s;
  if (mods & kCtrl) s += "Ctrl+";
  if (mods & kAlt) s += "Alt+";
  if (mods & kShift) s += "Shift+";
  return s + keyName(key);
}

const char* actionName(Action action) {
  switch (action) {
    case Action::None: return "none";
    case Action::PlaceWidgetOrColour: return "place-widget";
    case Action::RemoveWidget: return "remove-widget";
    case Action::WidgetAlpha: return "widget-alpha";
    case Action::DisableSnapping: return "disable-snapping";
    case Action::LoadTf2d: return "load-tf2d";
    case Action::SaveTf2d: return "save-tf2d";
    case Action::ClearTf2d: return "clear-tf2d";
    case Action::ConvertTf1d: return "convert-tf1d";
    case Action::ModeGradientMagnitude: return "mode-gm";
    case Action::ModeLhValues: return "mode-lh";
    case Action::ModeFeatureSize: return "mode-fs";
    case Action::ColouriseHistogram: return "colourise-histogram";
    case Action::ToolSolid: return "tool-solid";
    case Action::ToolPeak: return "tool-peak";
    case Action::ToolGauss: return "tool-gauss";
    case Action::ToolFree: return "tool-free";
    case Action::ToggleHelpLines: return "help-lines";
    case Action::ZoomCanvas: return "zoom-canvas";
    case Action::PanCanvas: return "pan-canvas";
    case Action::ZoomIn: return "zoom-in";
    case Action::ZoomOut: return "zoom-out";
    case Action::ZoomReset: return "zoom-reset";
    case Action::DeleteSelected: return "delete-selected";
    case Action::BringToFront: return "bring-to-front";
    case Action::SendToBack: return "send-to-back";
    case Action::NudgeLeft: return "nudge-left";
    case Action::NudgeRight: return "nudge-right";
    case Action::NudgeUp: return "nudge-up";
    case Action::NudgeDown: return "nudge-down";
    case Action::CancelDrag: return "cancel-drag";
    case Action::ToggleHelp: return "help";
    case Action::Screenshot: return "screenshot";
    case Action::ResetCamera: return "reset-camera";
    case Action::OpenScan: return "open-scan";
    case Action::SaveSession: return "save-session";
    case Action::LoadSession: return "load-session";
    case Action::ToggleShading: return "toggle-shading";
    case Action::ToggleClip: return "toggle-clip";
    case Action::Quit: return "quit";
  }
  return "?";
}

const std::vector<Hotkey>& hotkeyTable() {
  static const std::vector<Hotkey> table = {
      // Appendix A.5, in its order and wording.
      {Key::None, kNoMods, Action::PlaceWidgetOrColour, "Left Mouse Button", "Place a widget / set colour, opacity", true},
      {Key::None, kNoMods, Action::RemoveWidget, "Right Mouse Button", "Remove a widget", true},
      {Key::None, kNoMods, Action::WidgetAlpha, "Mouse Wheel", "Modify the opacity of the last used widget", true},
      {Key::L, kAlt, Action::LoadTf2d, "Alt+L", "Load a transfer function definition", true},
      {Key::S, kAlt, Action::SaveTf2d, "Alt+S", "Save a transfer function definition", true},
      {Key::E, kAlt, Action::ClearTf2d, "Alt+E", "Clear a transfer function definition", true},
      {Key::C, kAlt, Action::ConvertTf1d, "Alt+C", "Convert a transfer function definition (the 1D TF)", true},
      {Key::Num1, kAlt, Action::ModeGradientMagnitude, "Alt+1", "Switch to Gradient Magnitude mode", true},
      {Key::Num2, kAlt, Action::ModeLhValues, "Alt+2", "Switch to Low High mode", true},
      {Key::Num3, kAlt, Action::ModeFeatureSize, "Alt+3", "Switch to Feature Size mode", true},
      {Key::O, kAlt, Action::ColouriseHistogram, "Alt+O", "Colorise histograms", true},
      {Key::Num1, kCtrl, Action::ToolSolid, "Ctrl+1", "Use the Solid widget", true},
      {Key::Num2, kCtrl, Action::ToolPeak, "Ctrl+2", "Use the Peak widget", true},
      {Key::Num3, kCtrl, Action::ToolGauss, "Ctrl+3", "Use the Gauss widget", true},
      {Key::Num4, kCtrl, Action::ToolFree, "Ctrl+4", "Use the Free widget", true},
      {Key::H, kCtrl, Action::ToggleHelpLines, "Ctrl+H", "Show the widget Helplines", true},
      {Key::None, kShift, Action::DisableSnapping, "Shift", "Hold to disable Snapping (and shared-edge resizing)", true},
      // The viewer's own: the 2D canvas.
      {Key::None, kCtrl, Action::ZoomCanvas, "Ctrl+Mouse Wheel", "Zoom the 2D canvas about the cursor", false},
      {Key::None, kNoMods, Action::PanCanvas, "Middle Mouse Drag", "Pan the zoomed 2D canvas", false},
      {Key::Plus, kCtrl, Action::ZoomIn, "Ctrl+Plus", "Zoom into the 2D canvas", false},
      {Key::Minus, kCtrl, Action::ZoomOut, "Ctrl+Minus", "Zoom out of the 2D canvas", false},
      {Key::Num0, kCtrl, Action::ZoomReset, "Ctrl+0", "Show the whole 2D canvas", false},
      {Key::Delete, kNoMods, Action::DeleteSelected, "Delete", "Remove the selected widget", false},
      {Key::PageUp, kNoMods, Action::BringToFront, "Page Up", "Bring the selected widget to the front", false},
      {Key::PageDown, kNoMods, Action::SendToBack, "Page Down", "Send the selected widget to the back", false},
      {Key::Left, kNoMods, Action::NudgeLeft, "Left", "Move the selected widget left", false},
      {Key::Right, kNoMods, Action::NudgeRight, "Right", "Move the selected widget right", false},
      {Key::Up, kNoMods, Action::NudgeUp, "Up", "Move the selected widget up", false},
      {Key::Down, kNoMods, Action::NudgeDown, "Down", "Move the selected widget down", false},
      {Key::Escape, kNoMods, Action::CancelDrag, "Escape", "Cancel the drag in progress", false},
      // The viewer's own: the application.
      {Key::F1, kNoMods, Action::ToggleHelp, "F1", "Show or hide this help", false},
      {Key::F12, kNoMods, Action::Screenshot, "F12", "Save a screenshot", false},
      {Key::Home, kNoMods, Action::ResetCamera, "Home", "Reset the camera", false},
      {Key::O, kCtrl, Action::OpenScan, "Ctrl+O", "Open a scan", false},
      {Key::S, kCtrl, Action::SaveSession, "Ctrl+S", "Save the session", false},
      {Key::L, kCtrl, Action::LoadSession, "Ctrl+L", "Load a session", false},
      {Key::D, kAlt, Action::ToggleShading, "Alt+D", "Shaded or unshaded rendering", false},
      {Key::K, kAlt, Action::ToggleClip, "Alt+K", "Clip box on or off", false},
      {Key::Q, kCtrl, Action::Quit, "Ctrl+Q", "Quit", false},
  };
  return table;
}

Action dispatch(Key key, Mods mods) {
  if (key == Key::None) return Action::None;
  for (const Hotkey& h : hotkeyTable())
    if (h.key == key && h.mods == mods) return h.action;
  return Action::None;
}

std::vector<std::string> helpLines() {
  std::size_t width = 0;
  for (const Hotkey& h : hotkeyTable()) width = std::max(width, std::string(h.chord).size());
  std::vector<std::string> lines;
  for (const Hotkey& h : hotkeyTable()) {
    std::string chord = h.chord;
    chord.resize(width + 2, ' ');
    lines.push_back(chord + h.help);
  }
  return lines;
}

}  // namespace ctvdb::panel
