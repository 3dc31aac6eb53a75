// Stands in front of Debian 12's <antlr4-runtime.h> (the 4.9 C++ runtime) so that clang can
// compile it; GCC takes the header either way. Only src/frontend includes it (CMakeLists.txt puts
// this folder before the runtime's own include folder), and the system header is never edited.
//
// Why: antlr4 4.9's dfa::Vocabulary has `Vocabulary() = default;` and three `const std::vector`
// members without initialisers. libstdc++ 12's vector has a defaulted (not user-provided) default
// constructor, so by [class.default.ctor] clang deletes Vocabulary's default constructor, and
// misc/InterpreterDataReader.h, which default-constructs one, is an error. Giving the three
// members an empty initialiser while Vocabulary.h is read makes the defaulted constructor valid
// and changes neither the layout nor any out-of-line function of the library. Vocabulary.h is
// `#pragma once`, so the runtime's own includes of it below find it already read.
//
// The macros cover Vocabulary.h alone: its dependency antlr4-common.h (which brings in the
// standard headers) is read first, and they are undefined before the rest of the runtime, whose
// generated lexers declare static members of the same names.
#pragma once

#include <antlr4-common.h>

#define _literalNames _literalNames{}
#define _symbolicNames _symbolicNames{}
#define _displayNames _displayNames{}
#include <Vocabulary.h>
#undef _literalNames
#undef _symbolicNames
#undef _displayNames

#include_next <antlr4-runtime.h>
