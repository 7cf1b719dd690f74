#pragma once
/// JUnit XML, the test report CI systems read (Jenkins, GitLab, GitHub actions), in the shape of
/// Jenkins' junit-10.xsd (the schema of the Jenkins JUnit plugin, itself after Ant's
/// XMLJUnitResultFormatter):
///
///   <?xml version="1.0" encoding="UTF-8"?>
///   <testsuites name=".." tests="N" failures="F" errors="E" time="S">
///     <testsuite name=".." tests="N" failures="F" errors="E" skipped="0" time="S"
///                timestamp="2026-12-17T12:00:00">
///       <testcase name=".." classname=".." time="S">
///         <failure message=".." type="..">text</failure>    (zero or more)
///         <error message=".." type="..">text</error>        (zero or one)
///       </testcase>
///     </testsuite>
///   </testsuites>
///
/// `failures` counts the test cases with at least one failure and no error, `errors` those with an
/// error (a test case is counted once, as Ant and Jenkins do). Every attribute value and text is
/// XML-escaped (& < > " '), and characters XML 1.0 does not allow (control characters other than
/// tab, line feed and carriage return) become '?', so any message gives a well-formed file.

#include <optional>
#include <string>
#include <vector>

namespace teleop::app {

struct JUnitProblem {
  std::string message;  ///< one line, the attribute
  std::string type;     ///< what kind ("changed figure", "expectation", ...)
  std::string text;     ///< the element's content (details), may be multi-line
};

struct JUnitTestCase {
  std::string name;
  std::string classname;
  double time_s{0.0};
  std::vector<JUnitProblem> failures;
  std::optional<JUnitProblem> error;
};

struct JUnitTestSuite {
  std::string name;
  std::string timestamp;  ///< ISO 8601 without zone, "YYYY-MM-DDTHH:MM:SS" (UTC)
  std::vector<JUnitTestCase> cases;

  int failures() const;   ///< cases with a failure and no error
  int errors() const;     ///< cases with an error
  double time_s() const;  ///< the sum of the cases' times
};

/// The current UTC time as "YYYY-MM-DDTHH:MM:SS".
std::string UtcTimestamp();

/// The whole document, `name` the <testsuites> name.
std::string JUnitXml(const std::string& name, const std::vector<JUnitTestSuite>& suites);

/// Writes JUnitXml(name, suites) to `path` atomically (app/report/atomic_file.h). Throws
/// OutputError.
void WriteJUnitXml(const std::string& path, const std::string& name,
                   const std::vector<JUnitTestSuite>& suites);

}  // namespace teleop::app
