#include "cli/commands.h"
namespace j4d::cli {
int animateCommand(const AnimateArgs&) { return 1; }
int validateCommand(const std::string&) { return 1; }
int sampleCommand(const std::string&, int, bool) { return 1; }
int sheetCommand(const SheetArgs&) { return 1; }
int encodeCommand(const EncodeArgs&) { return 1; }
int benchCommand(const BenchArgs&) { return 1; }
}
