#pragma once
/// The library's own option declarations (every src/*/*_options.cpp and the critics')
/// name each member once: CHARGENAV_MEMBER(o, samples.vx) is `o.samples.vx,
/// "samples.vx"`, the member and its path as the two first arguments of an
/// OptionVisitor declaration (core/options.hpp), so a declared name is its member path
/// by construction (unless OptionMore::name says otherwise; tests/cli/
/// test_option_names.cpp lists those exceptions).
///
/// NB: a private header (not installed): the public API has no macro. A user's own
/// options pass the member and its name themselves: `v.real(o.gain, "gain", ...)`.
#define CHARGENAV_MEMBER(o, path) (o).path, #path
