#include "cli/commands.h"
namespace j4d::cli {
int benchCommand(const BenchArgs&) { return 1; }
}
