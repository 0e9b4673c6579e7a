#include "agent/http.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <mutex>

namespace sa::agent {
namespace {

void global_init() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

size_t on_body(char* data, size_t size, size_t n, void* user) {
  static_cast<std::string*>(user)->append(data, size * n);
  return size * n;
}

size_t on_header(char* data, size_t size, size_t n, void* user) {
  std::string line(data, size * n);
  auto colon = line.find(':');
  if (colon != std::string::npos) {
    std::string name = line.substr(0, colon), value = line.substr(colon + 1);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    auto trim = [](std::string& s) {
      while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
      size_t i = 0;
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      s.erase(0, i);
    };
    trim(value);
    (*static_cast<std::map<std::string, std::string>*>(user))[name] = value;
  }
  return size * n;
}

// Seconds as libcurl's milliseconds, rounded up: libcurl reads 0 as "no timeout", so a
// deadline a fraction of a millisecond away must not become one.
long curl_ms(double seconds) { return std::max(1L, static_cast<long>(std::ceil(seconds * 1000))); }

// Runs a prepared handle; owns the header list.
HttpResponse perform(CURL* curl, const std::string& url, curl_slist* list,
                     const HttpOptions& options) {
  HttpResponse r;
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, list);
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, on_body);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &r.body);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, on_header);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &r.headers);
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, curl_ms(options.timeout_s));
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, curl_ms(options.connect_timeout_s));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  CURLcode code = curl_easy_perform(curl);
  if (code != CURLE_OK) {
    r.status = 0;
    r.error = curl_easy_strerror(code);
    r.timed_out = code == CURLE_OPERATION_TIMEDOUT;
  } else {
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &r.status);
  }
  curl_slist_free_all(list);
  curl_easy_cleanup(curl);
  return r;
}

curl_slist* header_list(const std::vector<std::string>& headers, curl_slist* list = nullptr) {
  for (const auto& h : headers) list = curl_slist_append(list, h.c_str());
  return curl_slist_append(list, "Expect:");  // no 100-continue round trip
}

}  // namespace

HttpResponse http_post_json(const std::string& url, const std::string& body,
                            const std::vector<std::string>& headers, const HttpOptions& options) {
  global_init();
  CURL* curl = curl_easy_init();
  curl_slist* list =
      header_list(headers, curl_slist_append(nullptr, "Content-Type: application/json"));
  curl_easy_setopt(curl, CURLOPT_POST, 1L);
  curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  return perform(curl, url, list, options);
}

HttpResponse http_post_multipart(const std::string& url, const std::vector<MultipartField>& fields,
                                 const std::vector<std::string>& headers,
                                 const HttpOptions& options) {
  global_init();
  CURL* curl = curl_easy_init();
  curl_mime* mime = curl_mime_init(curl);
  for (const auto& f : fields) {
    curl_mimepart* part = curl_mime_addpart(mime);
    curl_mime_name(part, f.name.c_str());
    curl_mime_data(part, f.value.data(), f.value.size());
    if (!f.filename.empty()) curl_mime_filename(part, f.filename.c_str());
    if (!f.content_type.empty()) curl_mime_type(part, f.content_type.c_str());
  }
  curl_easy_setopt(curl, CURLOPT_MIMEPOST, mime);
  HttpResponse r = perform(curl, url, header_list(headers), options);
  curl_mime_free(mime);
  return r;
}

double parse_retry_after(const std::string& value) {
  if (value.empty() || value.size() > 64) return -1;
  // delta-seconds: digits only (strtod would take "inf", "nan", hex and exponents).
  if (value.find_first_not_of("0123456789.") == std::string::npos) {
    char* end = nullptr;
    double s = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || !std::isfinite(s)) return -1;
    return std::min(s, kMaxRetryAfterS);
  }
  time_t when = curl_getdate(value.c_str(), nullptr);
  if (when < 0) return -1;
  return std::clamp(std::difftime(when, std::time(nullptr)), 0.0, kMaxRetryAfterS);
}

}  // namespace sa::agent
