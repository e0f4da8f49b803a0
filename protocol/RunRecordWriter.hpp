// run.json: a RunRecord (base/RunRecord.hpp) as JSON of proto/run_record.proto, with the scene's
// text, the software and the protocol version added.
#pragma once

#include <string>

#include "base/RunRecord.hpp"

namespace flexdie {

void writeRunRecord(const RunRecord& record, const std::string& path);

}  // namespace flexdie
