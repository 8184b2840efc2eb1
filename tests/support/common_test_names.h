#pragma once
// The names most tests assert with, declared once for namespace mixme: gmock's AllOf,
// ElementsAre and HasSubstr, and test_support's error_of (input_error.h: the message of the
// InputError a call throws) and read_text (read_text.h: a file's bytes). A test file includes
// this instead of repeating the using-declarations; one that defines its own error_of or
// read_text overload keeps its own using-declarations (a local name would hide these).

#include <gmock/gmock.h>

#include "input_error.h"
#include "read_text.h"

namespace mixme {

using test_support::error_of;
using test_support::read_text;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

}  // namespace mixme
