// Command-line options that more than one tool takes (dynapack encode,
// dynapack-speed, dynapack-paper), on CLI11, so that they read and check
// their values the same way everywhere.
#ifndef DYNAPACK_TOOLS_TOOL_OPTIONS_H_
#define DYNAPACK_TOOLS_TOOL_OPTIONS_H_

#include <dynapack/dynapack.h>

#include <CLI/CLI.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace dynapack::tools {

// CLI11's help with the descriptions, explanations and footers wrapped to
// fit 80 columns (CLI11 2.1 writes each on one line, however long).
class WrappingFormatter : public CLI::Formatter {
 public:
  WrappingFormatter() { column_width(32); }
  std::string make_description(const CLI::App* app) const override {
    const std::string text = CLI::Formatter::make_description(app);
    return text.empty() ? text : Wrap(text, kColumns) + "\n";
  }
  std::string make_footer(const CLI::App* app) const override {
    const std::string text = CLI::Formatter::make_footer(app);
    return text.empty() ? text : Wrap(text, kColumns) + "\n";
  }
  std::string make_option_desc(const CLI::Option* option) const override {
    return Wrap(option->get_description(), kColumns - get_column_width());
  }
  std::string make_subcommand(const CLI::App* command) const override {
    std::stringstream out;
    CLI::detail::format_help(out, command->get_display_name(),
                             Wrap(command->get_description(), kColumns - get_column_width()),
                             get_column_width());
    return out.str();
  }

 private:
  static constexpr size_t kColumns = 79;  // the 80th left free, as terminals wrap there

  // Breaks `text` between words into lines of at most `room` characters.
  static std::string Wrap(const std::string& text, size_t room) {
    std::string wrapped, word;
    size_t line = 0;
    std::istringstream words(text);
    while (words >> word) {
      if (line > 0 && line + 1 + word.size() > room) {
        wrapped += '\n';
        line = 0;
      } else if (line > 0) {
        wrapped += ' ';
        ++line;
      }
      wrapped += word;
      line += word.size();
    }
    return wrapped;
  }
};

// A number above 0 (CLI::PositiveNumber's message names the largest double
// in full).
inline const CLI::Validator kPositive(
    [](const std::string& text) {
      double value = 0;
      return CLI::detail::lexical_cast(text, value) && value > 0 ? std::string()
                                                                 : "must be a positive number";
    },
    "> 0");

// --bits B: the paper's B, over the whole sequence's bounding box.
inline CLI::Option* AddBitsOption(CLI::App* app, int* bits) {
  return app
      ->add_option("--bits", *bits,
                   "quantization step = largest extent of the whole sequence's bounding box / "
                   "(2^B - 1)")
      ->type_name("B")
      ->check(CLI::Range(1, kMaxBits))
      ->capture_default_str();
}

// --predictor NAME: one of the names the Core gives its predictors.
inline CLI::Option* AddPredictorOption(CLI::App* app, Predictor* predictor) {
  std::vector<std::string> names;
  for (Predictor p : {Predictor::kSpace, Predictor::kTime, Predictor::kElp, Predictor::kReplica,
                      Predictor::kAuto, Predictor::kDefault})
    names.push_back(PredictorName(p));
  const std::string fallback = *predictor == Predictor::kDefault
                                   ? std::string("auto for a file with arrays, else elp")
                                   : std::string(PredictorName(*predictor));
  return app
      ->add_option_function<std::string>(
          "--predictor", [predictor](const std::string& name) { *predictor = *ParsePredictor(name); },
          "the predictor of the points (default " + fallback + ")")
      ->type_name("NAME")
      ->check(CLI::IsMember(names));
}

// An option taking a count from `least` to `most`.
inline CLI::Option* AddCountOption(CLI::App* app, const std::string& name, uint32_t* count,
                                   const std::string& description, const std::string& type_name,
                                   uint32_t least, uint32_t most) {
  return app->add_option(name, *count, description)
      ->type_name(type_name)
      ->check(CLI::Range(least, most))
      ->capture_default_str();
}

// --reference-window W: how many frames back a frame may be predicted from.
inline CLI::Option* AddReferenceWindowOption(CLI::App* app, uint32_t* window) {
  return AddCountOption(app, "--reference-window", window,
                        "predict each frame from any of the W before it (1: the one before); up to " +
                            std::to_string(kMaxReferenceWindow) +
                            " lets looped motion refer to its last cycle, holding W + 1 frames",
                        "W", 1, kMaxReferenceWindow);
}

// --pieces P: how many pieces the mesh is split into (format 2.2).
inline CLI::Option* AddPiecesOption(CLI::App* app, uint32_t* pieces) {
  return AddCountOption(app, "--pieces", pieces,
                        "split the mesh into P spatially coherent pieces, each coded on its own in "
                        "every frame (decodable alone, and coded and decoded on threads); 1: one mesh",
                        "P", 1, kMaxPieces);
}

// --threads N: threads coding or decoding pieces at once.
inline CLI::Option* AddThreadsOption(CLI::App* app, uint32_t* threads) {
  return AddCountOption(app, "--threads", threads,
                        "threads coding the pieces at once (0: one per core); decoding a file of one "
                        "piece runs a frame's positions and arrays at once",
                        "N", 0, 1024);
}

// --scratch DIR: where an archive's frames are unpacked.
inline CLI::Option* AddScratchOption(CLI::App* app, std::string* scratch) {
  return app
      ->add_option("--scratch", *scratch,
                   "unpack a .tar.xz into DIR and keep it there, for the next run to reuse "
                   "(default: a temporary folder, removed)")
      ->type_name("DIR");
}

}  // namespace dynapack::tools

#endif  // DYNAPACK_TOOLS_TOOL_OPTIONS_H_
