#pragma once

// Everything the pcl_greenseg command-line tools share, by concern: each tool is argument
// parsing and file handling around library calls, and all of it lives in these files once.

#include "stage_tool.h"
#include "tool_arguments.h"
#include "tool_batches.h"
#include "tool_inputs.h"
#include "tool_outputs.h"
