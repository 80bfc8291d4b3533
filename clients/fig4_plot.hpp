#pragma once
// Fig. 4 of the paper as one PNG of six panels, drawn by gnuplot from trace CSVs.
#include <filesystem>
#include <string>

namespace nadc::cli {

/// Draws `png_path` from the trace files (either may be empty: its curves are left out).
/// Throws std::runtime_error when gnuplot is missing or fails.
/// `s` as a single-quoted gnuplot string.
std::string gnuplotQuoted(const std::string& s);
/// Writes `text` to `script` and runs gnuplot on it; throws std::runtime_error with
/// gnuplot's output when it is missing or fails.
void runGnuplot(const std::filesystem::path& script, const std::string& text);

/// What a trace CSV holds, as far as the plots need it.
struct TraceFileInfo {
  long rows{0};
  bool adaptive{false};  ///< an estimator ran: some innovation ≠ 0 or trace(P) changed
};
/// Reads a trace CSV (docs/MODEL.md's format) and checks what the plots use: a header with
/// every plotted column, at least two rows, each with the header's field count and numbers
/// only. Throws std::invalid_argument naming the file, the line and what is wrong.
TraceFileInfo checkTraceCsv(const std::string& path);

/// Checks both files first (checkTraceCsv): nothing is written for a bad one. A gnuplot
/// failure removes the partial PNG.
void plotFig4(const std::string& adaptive_csv, const std::string& nonadaptive_csv,
              const std::string& png_path, const std::string& title);

}  // namespace nadc::cli
