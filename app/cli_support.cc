// The CLI11 layer shared by the subcommands (app/cli_support.hpp).
#include "cli_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <system_error>

#include "ctopt/core/error.hpp"
#include "ctopt/solver/robust_loss_kind.hpp"

namespace ctopt::app {

HelpFormatter::HelpFormatter(std::string usage, std::size_t column_width) : usage_(std::move(usage)) {
  this->column_width(column_width);
}

std::string HelpFormatter::make_help(const CLI::App* app, std::string, CLI::AppFormatMode mode) const {
  std::ostringstream out;
  out << "usage: " << usage_ << "\n\n";
  const std::string description = app->get_description();
  out << description;
  if (!description.empty() && description.back() != '\n') out << "\n";
  out << make_groups(app, mode);
  if (!app->get_footer().empty()) out << "\n" << app->get_footer();
  return out.str();
}

std::string HelpFormatter::make_option_name(const CLI::Option* option, bool is_positional) const {
  std::string names;
  for (const char c : CLI::Formatter::make_option_name(option, is_positional)) {
    names += c;
    if (c == ',') names += ' ';
  }
  return names;
}

void configure_command(CLI::App& app, const std::string& usage, std::size_t column_width) {
  app.formatter(std::make_shared<HelpFormatter>(usage, column_width));
  app.option_defaults()->group("options");
  app.set_help_flag("-h,--help", "this text");
  app.allow_extras();
}

bool asks_for_help(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(), [](const std::string& a) { return a == "-h" || a == "--help"; });
}

namespace {

/// The option of `app` whose name starts `message` ("--x: ..."), if any.
const CLI::Option* option_named_in(const CLI::App& app, const std::string& message) {
  const std::size_t colon = message.find(':');
  if (colon == std::string::npos) return nullptr;
  return app.get_option_no_throw(message.substr(0, colon));
}

std::string translate(const CLI::App& app, const CLI::ParseError& e) {
  const std::string message = e.what();
  const CLI::Option* option = option_named_in(app, message);
  if (dynamic_cast<const CLI::ValidationError*>(&e) && option) {
    // "<name>: <the validator's whole message>"
    return message.substr(message.find(':') + 2);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) && option) {
    if (message.find("missing") != std::string::npos) return "option " + option->get_name() + " needs a value";
    if (message.find("At Most") != std::string::npos) return "option " + option->get_name() + " given twice";
  }
  return message;
}

}  // namespace

void parse_arguments(CLI::App& app, const std::vector<std::string>& args, const std::string& command) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(std::move(reversed));
  } catch (const CLI::ParseError& e) {
    throw UsageError(translate(app, e));
  }
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_type_size() == 0) continue;
    // CLI11 takes the next argument as the value even if it is one of the command's options
    // ("--dump --dry-run" would dump into a directory named --dry-run and run for real).
    for (const std::string& value : option->results()) {
      if (value.size() > 2 && value.compare(0, 2, "--") == 0 &&
          app.get_option_no_throw(value.substr(0, value.find('='))) != nullptr)
        throw UsageError("option " + option->get_name() + " needs a value, not the option '" +
                         value.substr(0, value.find('=')) + "'");
    }
    if (option->get_items_expected_max() <= 1 && option->count() > 1)
      throw UsageError("option " + option->get_name() + " given twice");
  }
  const std::vector<std::string> extras = app.remaining();
  if (!extras.empty()) {
    const std::string& first = extras.front();
    if (first.size() > 1 && first[0] == '-')
      throw UsageError("unknown option '" + first.substr(0, first.find('=')) + "' (see ctopt " + command +
                       " --help)");
    throw UsageError("unexpected argument '" + first + "' (see ctopt " + command + " --help)");
  }
}

std::optional<double> to_double(std::string_view text) {
  double x = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(x))
    return std::nullopt;
  return x;
}

std::optional<std::int64_t> to_integer(std::string_view text) {
  std::int64_t x = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return x;
}

CLI::Validator number_check(std::string flag, std::function<bool(double)> accept, std::string expected) {
  return text_check([flag = std::move(flag), accept = std::move(accept), expected = std::move(expected)](
                        const std::string& text) -> std::string {
    const std::optional<double> x = to_double(text);
    if (!x) return flag + " '" + text + "': not a finite number, expected " + expected;
    if (!accept(*x)) return flag + " " + text + ": out of range, expected " + expected;
    return "";
  });
}

CLI::Validator integer_check(std::string flag, std::int64_t min, std::int64_t max, std::string expected) {
  return text_check([flag = std::move(flag), min, max, expected = std::move(expected)](const std::string& text)
                        -> std::string {
    const std::optional<std::int64_t> x = to_integer(text);
    if (!x) {
      const std::optional<double> real = to_double(text);
      if (real && std::floor(*real) == *real && text.find_first_of(".eE") == std::string::npos)
        return flag + " " + text + ": out of range, expected " + expected;  // beyond int64
      if (real) return flag + " " + text + ": not an integer, expected " + expected;
      return flag + " '" + text + "': not an integer, expected " + expected;
    }
    if (*x < min || *x > max) return flag + " " + text + ": out of range, expected " + expected;
    return "";
  });
}

std::string unwritable_file_reason(const std::string& flag, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const std::string what = "cannot write " + flag + " '" + path + "'";
  std::error_code ec;
  if (fs::is_directory(p, ec)) return what + ": it is a directory";
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(parent, ec)) return what + ": directory '" + parent.string() + "' does not exist";
  if (access(parent.c_str(), W_OK) != 0 || (fs::exists(p, ec) && access(p.c_str(), W_OK) != 0))
    return what + ": permission denied";
  return "";
}

void check_writable_file(const std::string& flag, const std::string& path) {
  if (const std::string why = unwritable_file_reason(flag, path); !why.empty()) throw InvalidArgument(why);
}

CLI::Validator text_check(std::function<std::string(const std::string&)> check) {
  return CLI::Validator([check = std::move(check)](std::string& text) { return check(text); }, "");
}

CLI::Option* add_checked_option(CLI::App& app, const char* name, std::string& target, const char* placeholder,
                                const std::string& text, const CLI::Validator& check) {
  return app.add_option(name, target, text)->option_text(placeholder)->check(check);
}

CLI::Validator path_check(const std::string& flag) {
  return text_check([flag](const std::string& text) {
    return text.empty() ? "option " + flag + " needs a non-empty value" : std::string();
  });
}

CLI::Validator choice_check(const std::string& flag, std::vector<std::string> choices, const std::string& expected) {
  return text_check([flag, choices = std::move(choices), expected](const std::string& text) {
    for (const std::string& c : choices)
      if (text == c) return std::string();
    return flag + " '" + text + "': unknown, expected " + expected;
  });
}

CLI::Validator library_check(std::function<void(const std::string&)> parse) {
  return text_check([parse = std::move(parse)](const std::string& text) -> std::string {
    try {
      parse(text);
      return "";
    } catch (const InvalidArgument& e) {
      return e.what();
    }
  });
}

CLI::Validator library_check(const std::string& flag, std::function<void(const std::string&)> parse) {
  return text_check([flag, parse = std::move(parse)](const std::string& text) -> std::string {
    try {
      parse(text);
      return "";
    } catch (const InvalidArgument& e) {
      return flag + " '" + text + "': " + e.what();
    }
  });
}

CLI::Validator loss_check(const std::string& flag) {
  return library_check(flag, [](const std::string& text) { parse_robust_loss(text); });
}

}  // namespace ctopt::app
