#pragma once
// Every piece of text that comes from outside the program (serials, DUT ids, messages, file names)
// goes through escape() before it is put into an HTML or SVG page, as element text or as a quoted
// attribute value: a serial "<script>…" then shows as text and never runs.
#include <string>
#include <string_view>

namespace tr::html {

// & < > " ' as character references; every other byte unchanged (the pages are UTF-8). Safe in
// element content and in attribute values quoted with " or '. Not for <script> or <style> bodies,
// URLs or unquoted attributes: the pages never put input there.
std::string escape(std::string_view text);

}  // namespace tr::html
