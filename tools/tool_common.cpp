#include "tool_common.h"
