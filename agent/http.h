// HTTP POST over libcurl for the LLM and transcription clients: JSON and multipart bodies,
// connect and total timeouts, the response status, headers and body. No retries here
// (agent/llm_client.h decides those).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace sa::agent {

struct HttpResponse {
  long status = 0;    // 0: no HTTP response (network error or timeout, see `error`)
  std::string error;  // curl's message when status is 0
  bool timed_out = false;
  std::string body;
  std::map<std::string, std::string> headers;  // lower-case names
};

struct HttpOptions {
  double timeout_s = 120;
  double connect_timeout_s = 10;
};

struct MultipartField {
  std::string name;
  std::string value;         // the text, or the file's bytes when `filename` is set
  std::string filename;      // set: a file part
  std::string content_type;  // for file parts
};

// `headers`: extra "Name: value" lines (Authorization, ...). Never logs them.
HttpResponse http_post_json(const std::string& url, const std::string& body,
                            const std::vector<std::string>& headers, const HttpOptions& options);
HttpResponse http_post_multipart(const std::string& url, const std::vector<MultipartField>& fields,
                                 const std::vector<std::string>& headers,
                                 const HttpOptions& options);

// Seconds to wait from a Retry-After header value (delta-seconds or an HTTP date); -1 if
// it cannot be read.
double parse_retry_after(const std::string& value);
constexpr double kMaxRetryAfterS = 3600;  // a longer wait is taken as this

}  // namespace sa::agent
