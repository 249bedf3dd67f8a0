#pragma once
// The rate-table schedule moved to core/schedule.hpp (docs/architecture.md), which also
// keeps the old sim:: names.
#include "imualign/core/schedule.hpp"
