#pragma once
// Shared by the reduced-model tests.
#include "support/problem_function.hpp"
