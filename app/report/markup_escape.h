#pragma once
/// Text for markup: XML 1.0 (W3C, section 2.4 "Character Data and Markup") and HTML (WHATWG HTML,
/// "Named character references") read the same five escapes, so JUnit XML and the reports share
/// one function.

#include <string>

namespace teleop::app {

/// `text` escaped for an attribute value or element content of XML or HTML: & < > " ' become
/// &amp; &lt; &gt; &quot; &apos;, and a control character other than tab, LF and CR (which XML
/// cannot carry at all) becomes '?'. Bytes of 0x80 and above (UTF-8) pass unchanged.
std::string EscapeMarkup(const std::string& text);

}  // namespace teleop::app
