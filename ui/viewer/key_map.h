// GLFW key codes <-> the panel's keys (ui/panel/hotkeys.h). ImGui 1.86's GLFW backend indexes
// io.KeysDown by GLFW key code, so real and scripted keys meet in the same place.
#pragma once
#include <vector>

#include "ui/panel/hotkeys.h"

namespace ctvdb::viewer {

// The GLFW key codes of a panel key (Plus and Minus have a main-keyboard and a keypad code);
// the first is the one scripts press.
std::vector<int> glfwKeysOf(panel::Key key);
// Every panel key but None, for polling.
const std::vector<panel::Key>& allPanelKeys();

}  // namespace ctvdb::viewer
