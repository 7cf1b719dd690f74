#include "app/report/junit_writer.h"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "app/report/atomic_file.h"
#include "app/report/markup_escape.h"

namespace teleop::app {
namespace {

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", s);
  return text;
}

void AppendProblem(const char* element, const JUnitProblem& problem, std::string* out) {
  *out += "      <";
  *out += element;
  *out += " message=\"" + EscapeMarkup(problem.message) + "\" type=\"" +
          EscapeMarkup(problem.type) + "\">" + EscapeMarkup(problem.text) + "</" + element + ">\n";
}

}  // namespace

int JUnitTestSuite::failures() const {
  int n = 0;
  for (const JUnitTestCase& c : cases) n += !c.error && !c.failures.empty() ? 1 : 0;
  return n;
}

int JUnitTestSuite::errors() const {
  int n = 0;
  for (const JUnitTestCase& c : cases) n += c.error ? 1 : 0;
  return n;
}

double JUnitTestSuite::time_s() const {
  double s = 0.0;
  for (const JUnitTestCase& c : cases) s += c.time_s;
  return s;
}

std::string UtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

std::string JUnitXml(const std::string& name, const std::vector<JUnitTestSuite>& suites) {
  int tests = 0;
  int failures = 0;
  int errors = 0;
  double time_s = 0.0;
  for (const JUnitTestSuite& suite : suites) {
    tests += static_cast<int>(suite.cases.size());
    failures += suite.failures();
    errors += suite.errors();
    time_s += suite.time_s();
  }
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<testsuites name=\"" + EscapeMarkup(name) + "\" tests=\"" + std::to_string(tests) +
         "\" failures=\"" + std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
         "\" time=\"" + Seconds(time_s) + "\">\n";
  for (const JUnitTestSuite& suite : suites) {
    out += "  <testsuite name=\"" + EscapeMarkup(suite.name) + "\" tests=\"" +
           std::to_string(suite.cases.size()) + "\" failures=\"" +
           std::to_string(suite.failures()) + "\" errors=\"" + std::to_string(suite.errors()) +
           "\" skipped=\"0\" time=\"" + Seconds(suite.time_s()) + "\" timestamp=\"" +
           EscapeMarkup(suite.timestamp) + "\">\n";
    for (const JUnitTestCase& c : suite.cases) {
      out += "    <testcase name=\"" + EscapeMarkup(c.name) + "\" classname=\"" +
             EscapeMarkup(c.classname) + "\" time=\"" + Seconds(c.time_s) + "\"";
      if (c.failures.empty() && !c.error) {
        out += "/>\n";
        continue;
      }
      out += ">\n";
      if (c.error) AppendProblem("error", *c.error, &out);
      for (const JUnitProblem& f : c.failures) AppendProblem("failure", f, &out);
      out += "    </testcase>\n";
    }
    out += "  </testsuite>\n";
  }
  out += "</testsuites>\n";
  return out;
}

void WriteJUnitXml(const std::string& path, const std::string& name,
                   const std::vector<JUnitTestSuite>& suites) {
  WriteFileAtomically(path, JUnitXml(name, suites));
}

}  // namespace teleop::app
