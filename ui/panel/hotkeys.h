// The viewer's hotkeys: the thesis's Appendix A.5 list for the 2D transfer-function panel, plus the
// viewer's own, as ONE table {key, modifiers, action, help text}. dispatch() looks a key up in it and
// the help overlay's lines come from it, so the two cannot disagree. Plain C++: the app maps GLFW
// keys onto panel::Key (letters, digits, F-keys, Delete, Escape, arrows ...); no GLFW or ImGui
// type appears here.
//
// A.5 (thesis wording in the help text):
//   Left Mouse Button   place a widget / set colour, opacity        (mouse row, not dispatched)
//   Right Mouse Button  remove a widget                             (mouse row)
//   Mouse Wheel         modify the opacity of the last used widget  (mouse row)
//   Alt+L load, Alt+S save, Alt+E clear, Alt+C convert (the 1D TF) a transfer function definition
//   Alt+1 Gradient Magnitude mode, Alt+2 Low High mode, Alt+3 Feature Size mode
//   Alt+O colourise histograms
//   Ctrl+1 Solid, Ctrl+2 Peak, Ctrl+3 Gauss, Ctrl+4 Free widget
//   Ctrl+H widget help lines
//   Shift               hold to disable snapping (and shared-edge resizing)   (modifier row)
// The viewer's own:
//   Ctrl+Wheel zoom the 2D canvas about the cursor, Middle drag pan it (mouse rows);
//   Ctrl+Plus / Ctrl+Minus zoom in / out about the view's centre, Ctrl+0 reset the zoom (§5.2);
//   Delete remove the selected widget; Page Up / Page Down bring it to the front / send it to the
//   back; arrows nudge it by one canvas unit; Escape cancel the drag in progress;
//   F1 help overlay; F12 screenshot; Home reset the camera; Ctrl+O open a scan; Ctrl+S save the
//   session; Ctrl+L load a session; Alt+D toggle the shaded variant of the render mode;
//   Alt+K toggle the clip box; Ctrl+Q quit.
//
// Matching is exact on the modifiers: Alt+1 does not match Alt+Shift+1 or 1.
#pragma once
#include <string>
#include <vector>

namespace ctvdb::panel {

enum class Key {
  None,
  A, B, C, D, E, F, G, H, I, J, K, L, M, N, O, P, Q, R, S, T, U, V, W, X, Y, Z,
  Num0, Num1, Num2, Num3, Num4, Num5, Num6, Num7, Num8, Num9,
  F1, F2, F3, F4, F5, F6, F7, F8, F9, F10, F11, F12,
  Delete, Backspace, Escape, Enter, Tab, Space,
  Left, Right, Up, Down, PageUp, PageDown, Home, End,
  Plus,   // '=' / '+' on the main keyboard and keypad '+'
  Minus,  // '-' and keypad '-'
};

// Modifier bits; a Mods value is their OR.
using Mods = unsigned;
inline constexpr Mods kNoMods = 0, kShift = 1, kCtrl = 2, kAlt = 4;

// "A".."Z", "0".."9", "F1".."F12", "Delete", "Backspace", "Escape", "Enter", "Tab", "Space",
// "Left", "Right", "Up", "Down", "PageUp", "PageDown", "Home", "End", "Plus", "Minus"; "None".
const char* keyName(Key key);
// The inverse of keyName, case-insensitive ("a", "f1", "pageup", "esc" and "del" too).
// Returns false for an unknown name.
bool parseKey(const std::string& name, Key* key);
// "Ctrl+Alt+Shift+" prefix (in that order) followed by keyName, e.g. "Alt+1", "Ctrl+H".
std::string chordName(Key key, Mods mods);

enum class Action {
  None,
  // A.5 mouse rows (never returned by dispatch; help text only)
  PlaceWidgetOrColour, RemoveWidget, WidgetAlpha, DisableSnapping,
  // A.5 keys
  LoadTf2d, SaveTf2d, ClearTf2d, ConvertTf1d,
  ModeGradientMagnitude, ModeLhValues, ModeFeatureSize,
  ColouriseHistogram,
  ToolSolid, ToolPeak, ToolGauss, ToolFree,
  ToggleHelpLines,
  // the viewer's own: 2D canvas
  ZoomCanvas, PanCanvas,  // mouse rows
  ZoomIn, ZoomOut, ZoomReset,
  DeleteSelected, BringToFront, SendToBack,
  NudgeLeft, NudgeRight, NudgeUp, NudgeDown,
  CancelDrag,
  // the viewer's own: application
  ToggleHelp, Screenshot, ResetCamera, OpenScan, SaveSession, LoadSession, ToggleShading, ToggleClip, Quit,
};

const char* actionName(Action action);  // "load-tf2d", "mode-gm", "tool-solid", ... (stable, for logs/tests)

struct Hotkey {
  Key key = Key::None;  // Key::None: a mouse or modifier row (help text only)
  Mods mods = kNoMods;
  Action action = Action::None;
  const char* chord = "";  // what the user presses, e.g. "Alt+L", "Mouse Wheel"
  const char* help = "";   // e.g. "Load a transfer function definition"
  bool thesis = false;     // true for the rows of the thesis's A.5 list
};

// The whole table, A.5 rows first in the thesis's order, then the viewer's own.
const std::vector<Hotkey>& hotkeyTable();

// The action bound to (key, mods), Action::None if none.
Action dispatch(Key key, Mods mods);

// One line per table row, "CHORD  HELP" with the chords padded to one column.
std::vector<std::string> helpLines();

}  // namespace ctvdb::panel
