#!/usr/bin/env python3
"""A scripted OpenAI-compatible chat server on 127.0.0.1, for running the LLM director's path
end to end without a model (the paper table's "director (LLM, scripted)" row, tests, demos).

    scripts/llm_server.py --replies experiments/llm_director_replies.json [--port 18734]
                          [--port-file PATH]

POST .../chat/completions answers with the next scripted reply of the request's module (the
`response_format.json_schema.name` the director sends), in the file format of the `mock`
backend: {"replies": {"<module>": [reply, ...]}} -- a JSON object is sent as its text, a string
verbatim; each module's list in order, its last reply repeating. A module without replies gets
HTTP 404 naming it. Python's standard library only; stops on SIGINT/SIGTERM.
"""
import argparse
import json
import signal
import sys
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--replies", required=True)
    ap.add_argument("--port", type=int, default=0, help="0: any free port")
    ap.add_argument("--port-file", help="write the port here once listening")
    args = ap.parse_args()
    try:
        with open(args.replies) as f:
            replies = json.load(f)["replies"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{args.replies}: {e}")
    lock = threading.Lock()
    served = {m: 0 for m in replies}

    class Handler(BaseHTTPRequestHandler):
        def log_message(self, fmt, *a):
            pass

        def send(self, status, body):
            data = json.dumps(body).encode()
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def do_POST(self):
            n = int(self.headers.get("Content-Length", "0"))
            try:
                req = json.loads(self.rfile.read(n) or b"{}")
            except ValueError:
                return self.send(400, {"error": {"message": "the body is not JSON"}})
            if not self.path.endswith("/chat/completions"):
                return self.send(404, {"error": {"message": f"no route {self.path}"}})
            module = req.get("response_format", {}).get("json_schema", {}).get("name", "")
            if module not in replies:
                return self.send(404, {"error": {"message": f"no replies for module '{module}'"}})
            with lock:
                i = min(served[module], len(replies[module]) - 1)
                served[module] += 1
            reply = replies[module][i]
            text = reply if isinstance(reply, str) else json.dumps(reply)
            self.send(200, {
                "id": f"scripted-{module}-{served[module]}",
                "object": "chat.completion",
                "model": req.get("model", "scripted"),
                "choices": [{"index": 0, "finish_reason": "stop",
                             "message": {"role": "assistant", "content": text}}],
                "usage": {"prompt_tokens": 0, "completion_tokens": 0, "total_tokens": 0},
            })

    server = ThreadingHTTPServer(("127.0.0.1", args.port), Handler)
    port = server.server_address[1]
    if args.port_file:
        with open(args.port_file + ".tmp", "w") as f:
            f.write(f"{port}\n")
        import os
        os.replace(args.port_file + ".tmp", args.port_file)
    print(f"llm_server: http://127.0.0.1:{port}/v1 ({args.replies})", flush=True)
    signal.signal(signal.SIGTERM, lambda *a: threading.Thread(target=server.shutdown).start())
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    server.server_close()


if __name__ == "__main__":
    main()
