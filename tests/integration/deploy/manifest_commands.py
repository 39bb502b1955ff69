"""Prints every container command line and every ConfigMap of the given
Kubernetes manifests, one JSON object a line. A container: where it is,
the morphogrid arguments (for a container that runs the image's
entrypoint, morphogrid, or names morphogrid as its command) and the pod's
terminationGracePeriodSeconds; a container that runs another program has
"args": null, unless its command mentions morphogrid (then the script
fails: a command line it cannot check). A ConfigMap: where it is and its
data. Exit 2 on a file it cannot read."""
import json
import os
import sys

import yaml


def containers(doc):
    spec = (doc.get("spec") or {}).get("template", {}).get("spec")
    if not spec:
        return
    grace = spec.get("terminationGracePeriodSeconds", 30)
    for group in ("initContainers", "containers"):
        for c in spec.get(group) or []:
            yield c, grace


def morphogrid_args(where, c):
    command, args = c.get("command"), c.get("args") or []
    if command is None:
        return args
    if os.path.basename(command[0]) == "morphogrid":
        return command[1:] + args
    if any("morphogrid " in word for word in command + args):
        sys.exit(f"{where}: runs morphogrid through {command[0]}, which this check cannot read")
    return None


def main(paths):
    for path in paths:
        try:
            docs = list(yaml.safe_load_all(open(path)))
        except (OSError, yaml.YAMLError) as e:
            print(f"{path}: {e}", file=sys.stderr)
            return 2
        for doc in filter(None, docs):
            if doc.get("kind") == "ConfigMap":
                where = f"{os.path.basename(path)}: ConfigMap/{doc['metadata']['name']}"
                print(json.dumps({"where": where, "configmap": doc.get("data", {})}))
                continue
            for c, grace in containers(doc):
                where = f"{os.path.basename(path)}: {doc['kind']}/{doc['metadata']['name']} container {c['name']}"
                print(json.dumps({"where": where, "args": morphogrid_args(where, c), "grace": grace}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
