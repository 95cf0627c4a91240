#pragma once
// Saved runs as the report reads them. The reader lives in io (io/trace_reader.hpp), which the .daa export
// shares; the report uses it under its own names.

#include <deconflict/io/trace_reader.hpp>

namespace deconflict::report {

using io::Cat;
using io::Col;
using io::kCategoryNames;
using io::kColumnNames;
using io::kNumCats;
using io::kNumCols;
using io::kVocabulary;
using io::readRun;
using io::readTrace;
using io::Run;
using io::Trace;
using io::Track;

}  // namespace deconflict::report
