// The --script format: every event kind, panel addressing, modifiers, and errors with line numbers.
#include <gtest/gtest.h>

#include "io/input_error.h"
#include "tests/test_support.h"
#include "ui/panel/input_script.h"

namespace ctvdb::panel {
namespace {

using Kind = ScriptEvent::Kind;

TEST(InputScript, ParsesEveryEventKind) {
  const std::string text =
      "# a comment line\n"
      "\n"
      "move 10 20\n"
      "down left 1 2\n"
      "up right 3.5 4   # trailing comment\n"
      "click middle 5 6 shift ctrl\n"
      "drag left 0 0 100 50\n"
      "drag right 0 0 100 50 3 alt\n"
      "wheel -2\n"
      "key f1\n"
      "key 1 alt\n"
      "key Ctrl+H\n"
      "wait 5\n"
      "ui save-session \"my session.json\"\n";
  const auto e = parseInputScript(text, "s.txt");
  ASSERT_EQ(e.size(), 12u);
  EXPECT_EQ(e[0].kind, Kind::Move);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_DOUBLE_EQ(e[0].x, 10);
  EXPECT_DOUBLE_EQ(e[0].y, 20);
  EXPECT_EQ(e[1].kind, Kind::Down);
  EXPECT_EQ(e[1].button, MouseButton::Left);
  EXPECT_EQ(e[2].kind, Kind::Up);
  EXPECT_EQ(e[2].button, MouseButton::Right);
  EXPECT_DOUBLE_EQ(e[2].x, 3.5);
  EXPECT_EQ(e[3].kind, Kind::Click);
  EXPECT_EQ(e[3].button, MouseButton::Middle);
  EXPECT_EQ(e[3].mods, kShift | kCtrl);
  EXPECT_EQ(e[4].kind, Kind::Drag);
  EXPECT_EQ(e[4].steps, 8) << "the default";
  EXPECT_DOUBLE_EQ(e[4].x1, 100);
  EXPECT_DOUBLE_EQ(e[4].y1, 50);
  EXPECT_EQ(e[5].steps, 3);
  EXPECT_EQ(e[5].mods, kAlt);
  EXPECT_EQ(e[6].kind, Kind::Wheel);
  EXPECT_DOUBLE_EQ(e[6].wheel, -2);
  EXPECT_EQ(e[7].kind, Kind::Key);
  EXPECT_EQ(e[7].key, Key::F1);
  EXPECT_EQ(e[8].key, Key::Num1);
  EXPECT_EQ(e[8].mods, kAlt);
  EXPECT_EQ(e[9].key, Key::H);
  EXPECT_EQ(e[9].mods, kCtrl);
  EXPECT_EQ(e[10].kind, Kind::Wait);
  EXPECT_EQ(e[10].frames, 5);
  EXPECT_EQ(e[11].kind, Kind::Ui);
  EXPECT_EQ(e[11].command, "save-session");
  EXPECT_EQ(e[11].args, (std::vector<std::string>{"my session.json"}));
  for (const auto& ev : e) EXPECT_EQ(ev.target, ScriptTarget::Window);
}

TEST(InputScript, PanelEventsCarryThePanelsOwnCoordinates) {
  const auto e = parseInputScript(
      "tf2d click left 100 120\n"
      "tf2d drag left 10 10 40 10 2 shift\n"
      "tf2d wheel 100 120 3\n"
      "tf1d click right 0.5 0.25\n"
      "view drag left 0.5 0.5 0.7 0.5\n"
      "ui mode lh\n"
      "ui tool gauss\n"
      "ui select-pore 0\n",
      "s.txt");
  ASSERT_EQ(e.size(), 8u);
  EXPECT_EQ(e[0].target, ScriptTarget::Tf2d);
  EXPECT_EQ(e[0].kind, Kind::Click);
  EXPECT_DOUBLE_EQ(e[0].y, 120);
  EXPECT_EQ(e[1].mods, kShift);
  EXPECT_EQ(e[1].steps, 2);
  EXPECT_EQ(e[2].kind, Kind::Wheel);
  EXPECT_DOUBLE_EQ(e[2].x, 100);
  EXPECT_DOUBLE_EQ(e[2].wheel, 3);
  EXPECT_EQ(e[3].target, ScriptTarget::Tf1d);
  EXPECT_EQ(e[3].button, MouseButton::Right);
  EXPECT_EQ(e[4].target, ScriptTarget::View);
  EXPECT_DOUBLE_EQ(e[4].x1, 0.7);
  EXPECT_EQ(e[5].command, "mode");
  EXPECT_EQ(e[5].args, (std::vector<std::string>{"lh"}));
  EXPECT_EQ(e[7].args, (std::vector<std::string>{"0"}));
}

TEST(InputScript, FormattedEventsParseBack) {
  const auto e = parseInputScript(
      "move 1.25 2\nclick left 3 4 shift\ntf2d drag right 1 2 3 4 5 ctrl alt\nview wheel 0.5 0.5 -1\n"
      "key pageup\nkey s ctrl shift\nwait 0\nui load-tf2d \"a \\\"b\\\".tf2d\" x\nui \"two words\" 1\n",
      "s.txt");
  ASSERT_EQ(e.size(), 9u);
  EXPECT_EQ(e[7].args[0], "a \"b\".tf2d");
  for (const auto& ev : e) {
    const auto back = parseInputScript(formatScriptEvent(ev), "f");
    ASSERT_EQ(back.size(), 1u) << formatScriptEvent(ev);
    EXPECT_TRUE(back[0] == ev) << formatScriptEvent(ev);
  }
}

TEST(InputScript, ErrorsNameTheFileAndTheLine) {
  const struct {
    const char* text;
    int line;
    const char* fragment;
  } cases[] = {
      {"move 1 2\nmove 1\n", 2, "missing Y"},
      {"click left x 2\n", 1, "expected a number"},
      {"\n\n# c\nclick up 1 2\n", 4, "unknown button"},
      {"drag left 0 0 1 1 0\n", 1, "STEPS"},
      {"key hyper\n", 1, "unknown key"},
      {"key a shift shift\n", 1, "twice"},
      {"wait -1\n", 1, "FRAMES"},
      {"wait 1.5\n", 1, "whole number"},
      {"jump 1 2\n", 1, "unknown event"},
      {"tf2d key a\n", 1, "unknown event"},
      {"click left 1 2 super\n", 1, "unexpected"},
      {"ui\n", 1, "command name"},
      {"ui \"\" x\n", 1, "command name"},  // found by fuzz_input_script
      {"ui load \"unterminated\n", 1, "quote"},
      {"move 1 2\nmove 3 4\ntf2d\n", 3, "needs an event"},
  };
  for (const auto& c : cases) {
    try {
      parseInputScript(c.text, "script.txt");
      ADD_FAILURE() << "no error for: " << c.text;
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.file(), "script.txt");
      EXPECT_EQ(e.problem().rfind("line " + std::to_string(c.line) + ": ", 0), 0u) << e.what();
      EXPECT_NE(e.problem().find(c.fragment), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(readInputScript("/nonexistent/script.txt"), io::InputError);
  test::TempDir dir;
  test::writeText(dir.file("s.txt"), "key f12\r\nwait 2\r\n");
  const auto e = readInputScript(dir.file("s.txt"));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[1].frames, 2);
}

}  // namespace
}  // namespace ctvdb::panel
