#include "ui/viewer/key_map.h"

#include <GLFW/glfw3.h>

namespace ctvdb::viewer {

std::vector<int> glfwKeysOf(panel::Key key) {
  using K = panel::Key;
  const int k = static_cast<int>(key);
  if (key >= K::A && key <= K::Z) return {GLFW_KEY_A + (k - static_cast<int>(K::A))};
  if (key >= K::Num0 && key <= K::Num9) return {GLFW_KEY_0 + (k - static_cast<int>(K::Num0))};
  if (key >= K::F1 && key <= K::F12) return {GLFW_KEY_F1 + (k - static_cast<int>(K::F1))};
  switch (key) {
    case K::Delete: return {GLFW_KEY_DELETE};
    case K::Backspace: return {GLFW_KEY_BACKSPACE};
    case K::Escape: return {GLFW_KEY_ESCAPE};
    case K::Enter: return {GLFW_KEY_ENTER, GLFW_KEY_KP_ENTER};
    case K::Tab: return {GLFW_KEY_TAB};
    case K::Space: return {GLFW_KEY_SPACE};
    case K::Left: return {GLFW_KEY_LEFT};
    case K::Right: return {GLFW_KEY_RIGHT};
    case K::Up: return {GLFW_KEY_UP};
    case K::Down: return {GLFW_KEY_DOWN};
    case K::PageUp: return {GLFW_KEY_PAGE_UP};
    case K::PageDown: return {GLFW_KEY_PAGE_DOWN};
    case K::Home: return {GLFW_KEY_HOME};
    case K::End: return {GLFW_KEY_END};
    case K::Plus: return {GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD};
    case K::Minus: return {GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT};
    default: return {};
  }
}

const std::vector<panel::Key>& allPanelKeys() {
  static const std::vector<panel::Key> keys = [] {
    std::vector<panel::Key> out;
    for (int k = static_cast<int>(panel::Key::A); k <= static_cast<int>(panel::Key::Minus); ++k)
      out.push_back(static_cast<panel::Key>(k));
    return out;
  }();
  return keys;
}

}  // namespace ctvdb::viewer
