#include "ui/panel/input_script.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/input_error.h"

namespace ctvdb::panel {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Word {
  std::string text;
  bool quoted = false;
};

class LineError {
 public:
  explicit LineError(std::string what) : what_(std::move(what)) {}
  const std::string& what() const { return what_; }

 private:
  std::string what_;
};

// Splits a line into words; '#' outside quotes ends it.
std::vector<Word> splitWords(const std::string& line) {
  std::vector<Word> words;
  std::size_t i = 0;
  while (i < line.size()) {
    const char c = line[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#') break;
    Word w;
    if (c == '"') {
      w.quoted = true;
      ++i;
      bool closed = false;
      while (i < line.size()) {
        const char d = line[i++];
        if (d == '\\' && i < line.size()) {
          w.text += line[i++];
        } else if (d == '"') {
          closed = true;
          break;
        } else {
          w.text += d;
        }
      }
      if (!closed) throw LineError("unterminated quote");
    } else {
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != '#') w.text += line[i++];
    }
    words.push_back(std::move(w));
  }
  return words;
}

double number(const std::vector<Word>& words, std::size_t i, const char* what) {
  if (i >= words.size()) throw LineError(std::string("missing ") + what);
  const std::string& s = words[i].text;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    throw LineError(std::string("expected a number for ") + what + ", got '" + s + "'");
  return v;
}

int integer(const std::vector<Word>& words, std::size_t i, const char* what) {
  const double v = number(words, i, what);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw LineError(std::string("expected a whole number for ") + what + ", got '" + words[i].text + "'");
  return static_cast<int>(v);
}

bool parseButton(const std::string& s, MouseButton* b) {
  const std::string n = lower(s);
  if (n == "left") *b = MouseButton::Left;
  else if (n == "right") *b = MouseButton::Right;
  else if (n == "middle") *b = MouseButton::Middle;
  else return false;
  return true;
}

bool parseMod(const std::string& s, Mods* m) {
  const std::string n = lower(s);
  if (n == "shift") *m = kShift;
  else if (n == "ctrl" || n == "control") *m = kCtrl;
  else if (n == "alt") *m = kAlt;
  else return false;
  return true;
}

bool isNumber(const std::string& s) {
  if (s.empty()) return false;
  std::size_t used = 0;
  try {
    std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size();
}

// Modifiers from words[i..]; every remaining word must be one, each at most once.
Mods parseMods(const std::vector<Word>& words, std::size_t i) {
  Mods mods = kNoMods;
  for (; i < words.size(); ++i) {
    Mods m;
    if (!parseMod(words[i].text, &m)) throw LineError("unexpected '" + words[i].text + "' (modifiers: shift, ctrl, alt)");
    if (mods & m) throw LineError("modifier '" + lower(words[i].text) + "' given twice");
    mods |= m;
  }
  return mods;
}

// "ui NAME ARGS...".
ScriptEvent parseUi(const std::vector<Word>& words) {
  if (words.size() < 2 || words[1].text.empty()) throw LineError("'ui' needs a command name");
  ScriptEvent e;
  e.kind = ScriptEvent::Kind::Ui;
  e.command = lower(words[1].text);
  for (std::size_t k = 2; k < words.size(); ++k) e.args.push_back(words[k].text);
  return e;
}

// The button word at words[a] of event `head`.
MouseButton parseButtonArg(const std::vector<Word>& words, std::size_t a, const std::string& head) {
  if (a >= words.size()) throw LineError("'" + head + "' needs a button (left, right, middle)");
  MouseButton b;
  if (!parseButton(words[a].text, &b)) throw LineError("unknown button '" + words[a].text + "' (left, right, middle)");
  return b;
}

// "drag BUTTON X0 Y0 X1 Y1 [STEPS] [MODS]" from words[a] (the button).
void parseDrag(const std::vector<Word>& words, std::size_t a, ScriptEvent& e) {
  e.kind = ScriptEvent::Kind::Drag;
  e.button = parseButtonArg(words, a, "drag");
  e.x = number(words, a + 1, "X0");
  e.y = number(words, a + 2, "Y0");
  e.x1 = number(words, a + 3, "X1");
  e.y1 = number(words, a + 4, "Y1");
  std::size_t k = a + 5;
  if (k < words.size() && isNumber(words[k].text)) {
    e.steps = integer(words, k, "STEPS");
    if (e.steps < 1) throw LineError("STEPS must be at least 1");
    ++k;
  }
  e.mods = parseMods(words, k);
}

// "wheel [X Y] DY [MODS]" from words[a]; the point only over a panel.
void parseWheel(const std::vector<Word>& words, std::size_t a, bool panel, ScriptEvent& e) {
  e.kind = ScriptEvent::Kind::Wheel;
  if (panel) {
    e.x = number(words, a, "X");
    e.y = number(words, a + 1, "Y");
    a += 2;
  }
  e.wheel = number(words, a, "DY");
  e.mods = parseMods(words, a + 1);
}

// "key NAME [MODS]" from words[a], NAME possibly a chord ("alt+1", "ctrl+shift+s").
void parseKeyEvent(const std::vector<Word>& words, std::size_t a, ScriptEvent& e) {
  e.kind = ScriptEvent::Kind::Key;
  if (a >= words.size()) throw LineError("'key' needs a key name");
  std::string name = words[a].text;
  Mods chordMods = kNoMods;
  while (true) {
    const auto plus = name.find('+');
    if (plus == std::string::npos || plus + 1 >= name.size()) break;
    Mods m;
    if (!parseMod(name.substr(0, plus), &m)) break;
    if (chordMods & m) throw LineError("modifier given twice in '" + words[a].text + "'");
    chordMods |= m;
    name = name.substr(plus + 1);
  }
  if (!parseKey(name, &e.key)) throw LineError("unknown key '" + name + "'");
  const Mods rest = parseMods(words, a + 1);
  if (rest & chordMods) throw LineError("modifier given twice");
  e.mods = chordMods | rest;
}

// "wait FRAMES" from words[a].
void parseWait(const std::vector<Word>& words, std::size_t a, ScriptEvent& e) {
  e.kind = ScriptEvent::Kind::Wait;
  e.frames = integer(words, a, "FRAMES");
  if (e.frames < 0) throw LineError("FRAMES must be >= 0");
  if (a + 1 < words.size()) throw LineError("unexpected '" + words[a + 1].text + "'");
}

ScriptEvent parseLine(const std::vector<Word>& words) {
  std::string head = lower(words[0].text);
  if (head == "ui") return parseUi(words);
  ScriptEvent e;
  std::size_t i = 0;
  ScriptTarget target;
  if (parseTarget(head, &target)) {
    e.target = target;
    if (words.size() < 2) throw LineError("'" + head + "' needs an event");
    i = 1;
    head = lower(words[1].text);
  }
  const bool panel = e.target != ScriptTarget::Window;
  const std::size_t a = i + 1;  // first argument
  if (head == "move") {
    e.kind = ScriptEvent::Kind::Move;
    e.x = number(words, a, "X");
    e.y = number(words, a + 1, "Y");
    e.mods = parseMods(words, a + 2);
  } else if (head == "down" || head == "up" || head == "click") {
    e.kind = head == "down" ? ScriptEvent::Kind::Down : head == "up" ? ScriptEvent::Kind::Up : ScriptEvent::Kind::Click;
    e.button = parseButtonArg(words, a, head);
    e.x = number(words, a + 1, "X");
    e.y = number(words, a + 2, "Y");
    e.mods = parseMods(words, a + 3);
  } else if (head == "drag") {
    parseDrag(words, a, e);
  } else if (head == "wheel") {
    parseWheel(words, a, panel, e);
  } else if (head == "key" && !panel) {
    parseKeyEvent(words, a, e);
  } else if (head == "wait" && !panel) {
    parseWait(words, a, e);
  } else {
    throw LineError("unknown event '" + words[i].text + "'" +
                    (panel ? " (move, down, up, click, drag, wheel)"
                           : " (move, down, up, click, drag, wheel, key, wait, ui, tf2d, tf1d, view, axial, coronal, sagittal)"));
  }
  return e;
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

const char* buttonName(MouseButton b) {
  switch (b) {
    case MouseButton::Left: return "left";
    case MouseButton::Right: return "right";
    case MouseButton::Middle: return "middle";
  }
  return "?";
}

std::string quote(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '#' || c == '\\') plain = false;
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool parseTarget(const std::string& name, ScriptTarget* target) {
  for (ScriptTarget t : {ScriptTarget::Window, ScriptTarget::Tf2d, ScriptTarget::Tf1d, ScriptTarget::View, ScriptTarget::Axial,
                         ScriptTarget::Coronal, ScriptTarget::Sagittal})
    if (name == toString(t)) {
      *target = t;
      return true;
    }
  return false;
}

const char* toString(ScriptTarget target) {
  switch (target) {
    case ScriptTarget::Window: return "window";
    case ScriptTarget::Tf2d: return "tf2d";
    case ScriptTarget::Tf1d: return "tf1d";
    case ScriptTarget::View: return "view";
    case ScriptTarget::Axial: return "axial";
    case ScriptTarget::Coronal: return "coronal";
    case ScriptTarget::Sagittal: return "sagittal";
  }
  return "?";
}

bool ScriptEvent::operator==(const ScriptEvent& o) const {
  return kind == o.kind && target == o.target && button == o.button && x == o.x && y == o.y && x1 == o.x1 &&
         y1 == o.y1 && steps == o.steps && wheel == o.wheel && key == o.key && mods == o.mods && frames == o.frames &&
         command == o.command && args == o.args;
}

std::vector<ScriptEvent> parseInputScript(const std::string& text, const std::string& nameForErrors) {
  std::vector<ScriptEvent> events;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    try {
      const std::vector<Word> words = splitWords(line);
      if (words.empty()) continue;
      ScriptEvent e = parseLine(words);
      e.line = number;
      events.push_back(std::move(e));
    } catch (const LineError& err) {
      throw io::InputError(nameForErrors, "line " + std::to_string(number) + ": " + err.what());
    }
  }
  return events;
}

std::vector<ScriptEvent> readInputScript(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "cannot open the script");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw io::InputError(path, "cannot read the script");
  return parseInputScript(s.str(), path);
}

std::string formatScriptEvent(const ScriptEvent& e) {
  std::string s;
  if (e.kind == ScriptEvent::Kind::Ui) {
    s = "ui " + quote(e.command);  // a quoted name ("a b") parses back to itself
    for (const auto& a : e.args) s += " " + quote(a);
    return s;
  }
  if (e.target != ScriptTarget::Window) s = std::string(toString(e.target)) + " ";
  switch (e.kind) {
    case ScriptEvent::Kind::Move: s += "move " + formatNumber(e.x) + " " + formatNumber(e.y); break;
    case ScriptEvent::Kind::Down:
    case ScriptEvent::Kind::Up:
    case ScriptEvent::Kind::Click:
      s += e.kind == ScriptEvent::Kind::Down ? "down " : e.kind == ScriptEvent::Kind::Up ? "up " : "click ";
      s += std::string(buttonName(e.button)) + " " + formatNumber(e.x) + " " + formatNumber(e.y);
      break;
    case ScriptEvent::Kind::Drag:
      s += "drag " + std::string(buttonName(e.button)) + " " + formatNumber(e.x) + " " + formatNumber(e.y) + " " +
           formatNumber(e.x1) + " " + formatNumber(e.y1) + " " + std::to_string(e.steps);
      break;
    case ScriptEvent::Kind::Wheel:
      s += "wheel ";
      if (e.target != ScriptTarget::Window) s += formatNumber(e.x) + " " + formatNumber(e.y) + " ";
      s += formatNumber(e.wheel);
      break;
    case ScriptEvent::Kind::Key: s += "key " + lower(keyName(e.key)); break;
    case ScriptEvent::Kind::Wait: s += "wait " + std::to_string(e.frames); break;
    case ScriptEvent::Kind::Ui: break;
  }
  if (e.mods & kShift) s += " shift";
  if (e.mods & kCtrl) s += " ctrl";
  if (e.mods & kAlt) s += " alt";
  return s;
}

}  // namespace ctvdb::panel
