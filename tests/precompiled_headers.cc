// The translation unit that carries the tests' precompiled headers
// (tests/CMakeLists.txt): the headers come in through the compiler's
// -include, so nothing else is needed here.
