// The dashboard page (dashboard.html), served by coordinator/dashboard.
// Reads /api/status every 2 s and draws: the topology graph (Tier-1
// grounds, pools, Tier-2 grounds as SVG), one Chart.js chart per ground
// (best and mean against tournaments, from /api/curve), the pools with
// their members, the workers, and a replay panel (/api/replay into
// MgReplay.mount from replay_viewer.js).
//
// URL parameters: ?experiment=ID shows that experiment (default: the
// latest running one, else the latest); ?replay=ID opens that
// individual's replay on load.
//
// Test hooks in the DOM: body[data-ready="1"] once the first status is
// drawn; body[data-drawn] counts the refreshes drawn completely (status
// fetched, graph, pools and workers drawn, every changed curve fetched and
// its chart updated), so a test waits for data-drawn to pass a value it
// has seen; body[data-grounds], body[data-pools] of the shown experiment;
// the graph's svg[data-nodes] (grounds + pools) and [data-edges];
// .mg-chart[data-curve-points] per ground; body[data-errors] and the
// hidden #mg-errors (JSON list) collect window errors, unhandled
// rejections and console.error calls; body[data-replay-frame-changes]
// counts the replay viewer's frame changes (#mg-replay[data-replay-frame]);
// body[data-evaluation] is the shown experiment's evaluation mode
// ("physics", "stand_in"), and #mg-stand-in is visible for "stand_in".
(function () {
  "use strict";

  // ---- error collection (installed before the libraries load)
  var errors = [];
  function recordError(text) {
    errors.push(String(text));
    var el = document.getElementById("mg-errors");
    if (el) el.textContent = JSON.stringify(errors);
    if (document.body) document.body.dataset.errors = String(errors.length);
  }
  window.addEventListener("error", function (e) {
    recordError("error: " + (e.message || e) + (e.filename ? " at " + e.filename + ":" + e.lineno : ""));
  });
  window.addEventListener("unhandledrejection", function (e) {
    recordError("unhandled rejection: " + (e.reason && e.reason.message ? e.reason.message : e.reason));
  });
  var consoleError = console.error;
  console.error = function () {
    recordError(Array.prototype.map.call(arguments, String).join(" "));
    return consoleError.apply(console, arguments);
  };

  var kRefreshMs = 2000;
  var kStates = ["waiting", "running", "finished", "failed", "cancelled"];
  var kStateColour = {
    waiting: "#9aa4b2", running: "#2f6fdb", finished: "#2e9d5b", failed: "#d64545", cancelled: "#e08a1e"
  };
  var kStateFill = {
    waiting: "#f1f3f6", running: "#e8f0fd", finished: "#e7f5ec", failed: "#fbeaea", cancelled: "#fcf1e3"
  };
  var SVG = "http://www.w3.org/2000/svg";

  var params = new URLSearchParams(window.location.search);
  var state = {
    experiment: params.has("experiment") ? Number(params.get("experiment")) : null,
    status: null,
    charts: {},      // ground id -> {chart, el, done}
    graphKey: "",
    replay: null,    // MgReplay controller
    replayObserver: null,
    replayId: null
  };

  // ---- small helpers
  function el(tag, attrs, children) {
    var node = document.createElement(tag);
    setAttrs(node, attrs);
    append(node, children);
    return node;
  }
  function svg(tag, attrs, children) {
    var node = document.createElementNS(SVG, tag);
    setAttrs(node, attrs);
    append(node, children);
    return node;
  }
  function setAttrs(node, attrs) {
    if (!attrs) return;
    Object.keys(attrs).forEach(function (k) {
      if (attrs[k] === null || attrs[k] === undefined) return;
      if (k === "text") node.textContent = attrs[k];
      else if (k === "onclick") node.addEventListener("click", attrs[k]);
      else node.setAttribute(k, attrs[k]);
    });
  }
  function append(node, children) {
    (children || []).forEach(function (c) {
      if (c === null || c === undefined) return;
      node.appendChild(typeof c === "string" ? document.createTextNode(c) : c);
    });
  }
  function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); }
  function fmt(x, digits) {
    if (x === null || x === undefined || typeof x !== "number" || !isFinite(x)) return "–";
    return x.toFixed(digits === undefined ? 3 : digits);
  }
  function stateOf(s) { return kStates.indexOf(s) >= 0 ? s : "waiting"; }
  function fetchJson(url) {
    return fetch(url, {cache: "no-store"}).then(function (r) {
      return r.json().then(function (body) {
        if (!r.ok) throw new Error((body && body.error) || ("HTTP " + r.status));
        return body;
      }, function () { throw new Error("HTTP " + r.status + ": not JSON"); });
    });
  }
  function setConnection(text, lost) {
    var c = document.getElementById("mg-connection");
    c.textContent = text;
    c.className = "mg-connection" + (lost ? " mg-lost" : "");
  }

  // ---- which experiment
  function chooseExperiment(status) {
    var list = status.experiments || [];
    if (!list.length) return null;
    if (state.experiment !== null) {
      for (var i = 0; i < list.length; ++i) if (list[i].id === state.experiment) return list[i];
    }
    var pick = list[list.length - 1];
    for (var j = list.length - 1; j >= 0; --j) {
      if (list[j].status === "running") { pick = list[j]; break; }
    }
    return pick;
  }
  function drawSelector(status, current) {
    var sel = document.getElementById("mg-experiment-select");
    var key = (status.experiments || []).map(function (e) { return e.id + ":" + e.name; }).join(",");
    if (sel.dataset.key !== key) {
      clear(sel);
      (status.experiments || []).forEach(function (e) {
        sel.appendChild(el("option", {value: e.id, text: e.id + " · " + e.name}));
      });
      sel.dataset.key = key;
    }
    if (current) sel.value = String(current.id);
    var badge = document.getElementById("mg-experiment-state");
    badge.textContent = current ? current.status : "no experiments";
    badge.className = "mg-badge mg-state-" + (current ? stateOf(current.status) : "waiting");
    // A stand-in experiment's fitness is no physics: say so beside its state.
    var standIn = document.getElementById("mg-stand-in");
    standIn.hidden = !(current && current.evaluation === "stand_in");
    standIn.title = current && current.note ? current.note : "";
    document.body.dataset.evaluation = current && current.evaluation ? current.evaluation : "";
  }

  // ---- topology graph
  var kGroundW = 236, kGroundH = 66, kPoolW = 176, kPoolH = 54, kRowGap = 18, kColGap = 130, kTop = 34;

  function promotionCount(exp, groundLabel, pool) {
    return (exp.promotions || []).filter(function (p) {
      return p.from_ground === groundLabel && p.pool === pool;
    }).length;
  }

  function layout(exp) {
    var tier1 = [], tier2 = [];
    (exp.grounds || []).forEach(function (g) { ((g.tier || 1) >= 2 ? tier2 : tier1).push(g); });
    var pools = exp.pools || [];
    var columns = [{title: "Tier 1", items: tier1, w: kGroundW, h: kGroundH, kind: "ground"}];
    if (pools.length) columns.push({title: "Pools", items: pools, w: kPoolW, h: kPoolH, kind: "pool"});
    if (tier2.length) columns.push({title: "Tier 2", items: tier2, w: kGroundW, h: kGroundH, kind: "ground"});
    var heights = columns.map(function (c) { return c.items.length * (c.h + kRowGap) - kRowGap; });
    var height = Math.max.apply(null, heights.concat([kGroundH]));
    var x = 12, nodes = {};
    columns.forEach(function (c, ci) {
      var y = kTop + (height - heights[ci]) / 2;
      c.x = x;
      c.items.forEach(function (item) {
        var key = (c.kind === "pool" ? "pool:" + item.name : "ground:" + item.label);
        nodes[key] = {x: x, y: y, w: c.w, h: c.h, item: item, kind: c.kind};
        y += c.h + kRowGap;
      });
      x += c.w + kColGap;
    });
    return {columns: columns, nodes: nodes, width: x - kColGap + 12, height: kTop + height + 12};
  }

  function edge(layer, from, to, label, seed) {
    // Left to right as a rule; a ground that promotes into a pool in an
    // earlier column (Tier 2 into a pool for Tier 3) points back.
    var forward = to.x > from.x;
    var x1 = forward ? from.x + from.w : from.x, y1 = from.y + from.h / 2;
    var x2 = forward ? to.x - 6 : to.x + to.w + 6, y2 = to.y + to.h / 2;
    var mx = (x1 + x2) / 2;
    var g = svg("g", {"class": "mg-edge" + (seed ? " mg-seed" : "")});
    g.appendChild(svg("path", {d: "M" + x1 + "," + y1 + " C" + mx + "," + y1 + " " + mx + "," + y2 + " " + x2 + "," + y2,
                               "marker-end": "url(#mg-arrow)"}));
    if (label) {
      var lx = mx, ly = (y1 + y2) / 2, w = 8 + 6.4 * label.length;
      g.appendChild(svg("rect", {x: lx - w / 2, y: ly - 9, width: w, height: 18, rx: 9}));
      g.appendChild(svg("text", {x: lx, y: ly + 4, "text-anchor": "middle", text: label}));
    }
    layer.appendChild(g);
  }

  function groundNode(n) {
    var g = n.item, st = stateOf(g.state);
    var total = g.tournaments_total || 0, done = g.tournaments_done || 0;
    var frac = total > 0 ? Math.min(1, done / total) : 0;
    var node = svg("g", {"class": "mg-node" + (g.best_individual ? " mg-clickable" : ""), "data-kind": "ground",
                         "data-state": st, "data-label": g.label, transform: "translate(" + n.x + "," + n.y + ")"});
    node.appendChild(svg("rect", {"class": "mg-box", width: n.w, height: n.h, rx: 8,
                                  fill: kStateFill[st], stroke: kStateColour[st]}));
    var kind = (g.task || "?") + (g.vision && g.vision.length ? " · " + g.vision.join(",") : "");
    node.appendChild(svg("text", {"class": "mg-title", x: 10, y: 18, text: g.label}));
    node.appendChild(svg("text", {"class": "mg-detail", x: n.w - 10, y: 18, "text-anchor": "end", text: kind}));
    node.appendChild(svg("text", {x: 10, y: 37, text: done + "/" + total + " tournaments · " + st}));
    node.appendChild(svg("text", {"class": "mg-detail", x: 10, y: 54,
                                  text: "best " + fmt(g.best) + " · mean " + fmt(g.mean)}));
    node.appendChild(svg("rect", {x: 0, y: n.h - 4, width: n.w, height: 4, rx: 2, fill: "#dfe4ec"}));
    node.appendChild(svg("rect", {x: 0, y: n.h - 4, width: n.w * frac, height: 4, rx: 2, fill: kStateColour[st]}));
    if (g.best_individual) {
      node.appendChild(svg("title", {text: "click: replay the best individual (#" + g.best_individual + ")"}));
      node.addEventListener("click", function () { openReplay(g.best_individual, g.label + " best"); });
    }
    return node;
  }

  function poolNode(n, exp) {
    var p = n.item, members = (p.members || []).length;
    var seeded = (exp.grounds || []).filter(function (g) { return g.source_pool === p.name; }).length;
    var node = svg("g", {"class": "mg-node", "data-kind": "pool", "data-label": p.name,
                         transform: "translate(" + n.x + "," + n.y + ")"});
    node.appendChild(svg("rect", {"class": "mg-box", width: n.w, height: n.h, rx: n.h / 2,
                                  fill: "#f6f0fd", stroke: "#8a63d2"}));
    node.appendChild(svg("text", {"class": "mg-title", x: n.w / 2, y: 22, "text-anchor": "middle", text: p.name}));
    node.appendChild(svg("text", {"class": "mg-detail", x: n.w / 2, y: 40, "text-anchor": "middle",
                                  text: members + " members · seeds " + seeded}));
    return node;
  }

  function drawGraph(exp) {
    var host = document.getElementById("mg-graph");
    var key = JSON.stringify([exp.id, exp.grounds, exp.pools, (exp.promotions || []).length]);
    if (key === state.graphKey) return;
    state.graphKey = key;
    var L = layout(exp);
    var root = svg("svg", {viewBox: "0 0 " + L.width + " " + L.height, width: L.width, height: L.height,
                           "data-nodes": String(Object.keys(L.nodes).length)});
    root.style.maxWidth = L.width + "px";
    var defs = svg("defs", {}, [svg("marker", {id: "mg-arrow", viewBox: "0 0 10 10", refX: 9, refY: 5,
                                               markerWidth: 7, markerHeight: 7, orient: "auto"},
                                        [svg("path", {d: "M0,0 L10,5 L0,10 z", fill: "#8d97a8"})])]);
    root.appendChild(defs);
    L.columns.forEach(function (c) {
      root.appendChild(svg("text", {"class": "mg-column-title", x: c.x + c.w / 2, y: 16, "text-anchor": "middle",
                                    text: c.title}));
    });
    var edges = svg("g", {}), nodes = svg("g", {}), edgeCount = 0;
    (exp.grounds || []).forEach(function (g) {
      var self = L.nodes["ground:" + g.label];
      if (g.promotion_pool && L.nodes["pool:" + g.promotion_pool]) {
        var n = promotionCount(exp, g.label, g.promotion_pool);
        edge(edges, self, L.nodes["pool:" + g.promotion_pool], n + (n === 1 ? " promotion" : " promotions"), false);
        ++edgeCount;
      }
      if (g.source_pool && L.nodes["pool:" + g.source_pool]) {
        var label = g.seed_individual ? "seed #" + g.seed_individual.individual : "seed";
        edge(edges, L.nodes["pool:" + g.source_pool], self, label, true);
        ++edgeCount;
      }
    });
    root.setAttribute("data-edges", String(edgeCount));
    Object.keys(L.nodes).forEach(function (k) {
      var n = L.nodes[k];
      nodes.appendChild(n.kind === "pool" ? poolNode(n, exp) : groundNode(n));
    });
    root.appendChild(edges);
    root.appendChild(nodes);
    clear(host);
    host.appendChild(root);
  }

  // ---- fitness charts
  function chartFor(g) {
    var entry = state.charts[g.id];
    if (entry) return entry;
    var canvas = el("canvas");
    var head = el("div", {"class": "mg-chart-head"}, [
      el("span", {"class": "mg-title", text: g.label}),
      el("span", {"class": "mg-detail"}),
      el("span", {"class": "mg-state"})
    ]);
    var box = el("div", {"class": "mg-chart", "data-ground": g.id, "data-curve-points": "0"},
                 [head, el("div", {"class": "mg-chart-canvas"}, [canvas])]);
    document.getElementById("mg-charts").appendChild(box);
    var chart = null;
    if (window.Chart) {
      chart = new window.Chart(canvas.getContext("2d"), {
        type: "line",
        data: {datasets: [
          {label: "best", data: [], borderColor: "#2f6fdb", backgroundColor: "#2f6fdb", borderWidth: 2,
           pointRadius: 0, tension: 0.15, spanGaps: true},
          {label: "mean", data: [], borderColor: "#e08a1e", backgroundColor: "#e08a1e", borderWidth: 1.5,
           borderDash: [5, 3], pointRadius: 0, tension: 0.15, spanGaps: true}
        ]},
        options: {
          animation: false,
          responsive: true,
          maintainAspectRatio: false,
          parsing: false,
          normalized: true,
          interaction: {mode: "index", intersect: false},
          plugins: {legend: {position: "top", align: "end", labels: {boxWidth: 14, font: {size: 11}}}},
          scales: {
            x: {type: "linear", min: 0, title: {display: true, text: "tournaments"}, ticks: {font: {size: 10}}},
            y: {title: {display: true, text: "fitness"}, ticks: {font: {size: 10}}}
          }
        }
      });
    } else {
      recordError("Chart.js did not load");
    }
    entry = {chart: chart, box: box, head: head, done: -1, state: ""};
    state.charts[g.id] = entry;
    return entry;
  }

  function updateChartHead(entry, g) {
    var st = stateOf(g.state);
    entry.head.children[1].textContent = (g.task || "") + (g.vision && g.vision.length ? " · " + g.vision.join(",") : "") + " · best " +
                                         fmt(g.best) + " · mean " + fmt(g.mean);
    entry.head.children[2].textContent = (g.tournaments_done || 0) + "/" + (g.tournaments_total || 0) + " " + st;
    entry.head.children[2].className = "mg-state mg-state-text-" + st;
  }

  function refreshCurve(g, entry) {
    return fetchJson("/api/curve?ground=" + encodeURIComponent(g.id)).then(function (curve) {
      var pts = curve.points || [];
      if (entry.chart) {
        entry.chart.data.datasets[0].data = pts.map(function (p) { return {x: p.tournaments, y: p.best}; });
        entry.chart.data.datasets[1].data = pts.map(function (p) { return {x: p.tournaments, y: p.mean}; });
        entry.chart.options.scales.x.max = Math.max(curve.tournaments_total || 0, 1);
        entry.chart.update("none");
      }
      entry.box.dataset.curvePoints = String(pts.length);
    });
  }

  function drawCharts(exp) {
    var wanted = {};
    var jobs = [];
    (exp.grounds || []).forEach(function (g) {
      if (g.id === null || g.id === undefined) return;
      wanted[g.id] = true;
      var entry = chartFor(g);
      updateChartHead(entry, g);
      // Refetch while the ground moves, and once more after it stops.
      if (entry.done !== g.tournaments_done || entry.state !== g.state) {
        entry.done = g.tournaments_done;
        entry.state = g.state;
        jobs.push(refreshCurve(g, entry));
      }
    });
    Object.keys(state.charts).forEach(function (id) {
      if (wanted[id]) return;
      var entry = state.charts[id];
      if (entry.chart) entry.chart.destroy();
      entry.box.remove();
      delete state.charts[id];
    });
    return Promise.all(jobs);
  }

  // ---- pools and workers
  function individualLink(id, what) {
    if (id === null || id === undefined) return el("span", {"class": "mg-empty", text: "–"});
    return el("a", {"class": "mg-individual", href: "?replay=" + id, "data-individual": id, text: "#" + id,
                    onclick: function (e) { e.preventDefault(); openReplay(id, what); }});
  }

  function drawPools(exp) {
    var host = document.getElementById("mg-pools");
    var key = JSON.stringify(exp.pools);
    if (host.dataset.key === key) return;
    host.dataset.key = key;
    clear(host);
    var pools = exp.pools || [];
    if (!pools.length) {
      host.appendChild(el("div", {"class": "mg-empty", text: "this topology has no pools"}));
      return;
    }
    pools.forEach(function (p) {
      host.appendChild(el("div", {"class": "mg-pool-name", text: p.name + " (" + (p.members || []).length + ")"}));
      if (!(p.members || []).length) {
        host.appendChild(el("div", {"class": "mg-empty", text: "no members yet"}));
        return;
      }
      var rows = p.members.map(function (m) {
        return el("tr", {}, [el("td", {}, [individualLink(m.individual, m.ground + " rank " + m.rank)]),
                             el("td", {text: m.ground}), el("td", {"class": "mg-num", text: String(m.rank)}),
                             el("td", {"class": "mg-num", text: fmt(m.fitness)})]);
      });
      host.appendChild(el("table", {}, [
        el("thead", {}, [el("tr", {}, [el("th", {text: "individual"}), el("th", {text: "from ground"}),
                                      el("th", {text: "rank"}), el("th", {text: "fitness"})])]),
        el("tbody", {}, rows)]));
    });
  }

  function cellText(v) {
    if (v === null || v === undefined) return "–";
    if (typeof v === "boolean") return v ? "yes" : "no";
    if (typeof v === "number") return Number.isInteger(v) ? String(v) : v.toFixed(1);
    if (typeof v === "object") return JSON.stringify(v);
    return String(v);
  }

  function drawWorkers(workers) {
    var host = document.getElementById("mg-workers");
    clear(host);
    if (!Array.isArray(workers) || !workers.length) {
      host.appendChild(el("div", {"class": "mg-empty", text: "no workers seen yet"}));
      return;
    }
    var columns = [];
    workers.forEach(function (w) {
      Object.keys(w || {}).forEach(function (k) { if (columns.indexOf(k) < 0) columns.push(k); });
    });
    // Known columns first, in this order; then any others as they come.
    var order = ["name", "alive", "busy", "evaluations", "evaluations_per_s", "batches", "last_seen", "id"];
    columns.sort(function (a, b) {
      var ia = order.indexOf(a), ib = order.indexOf(b);
      return (ia < 0 ? order.length : ia) - (ib < 0 ? order.length : ib);
    });
    // Columns that are empty for every worker say nothing.
    columns = columns.filter(function (k) {
      return workers.some(function (w) { return w && w[k] !== null && w[k] !== undefined && w[k] !== ""; });
    });
    host.appendChild(el("table", {"data-workers": workers.length}, [
      el("thead", {}, [el("tr", {}, columns.map(function (k) { return el("th", {text: k.replace(/_/g, " ")}); }))]),
      el("tbody", {}, workers.map(function (w) {
        return el("tr", {}, columns.map(function (k) {
          return el("td", {"class": typeof w[k] === "number" ? "mg-num" : null, text: cellText(w[k])});
        }));
      }))]));
  }

  // ---- replay
  function replayMessage(text, isError) {
    var m = document.getElementById("mg-replay-message");
    m.textContent = text;
    m.className = "mg-message" + (isError ? " mg-error" : "");
  }

  function openReplay(id, what) {
    id = String(id).trim().replace(/^#/, "");
    if (!/^[0-9]+$/.test(id) || Number(id) < 1) {
      document.getElementById("mg-replay-overlay").hidden = false;
      replayMessage("an individual id is a positive integer, got \"" + id + "\"", true);
      return Promise.resolve();
    }
    var container = document.getElementById("mg-replay");
    document.getElementById("mg-replay-overlay").hidden = false;
    document.getElementById("mg-replay-id").value = id;
    document.getElementById("mg-replay-title").textContent =
        "Replay of individual #" + id + (what ? " (" + what + ")" : "");
    replayMessage("simulating individual #" + id + " …", false);
    state.replayId = id;
    var u = new URL(window.location.href);
    u.searchParams.set("replay", id);
    window.history.replaceState(null, "", u.toString());
    return fetchJson("/api/replay?individual=" + id).then(function (trajectory) {
      if (state.replayId !== id) return;  // a newer request won
      if (state.replay) { state.replay.destroy(); state.replay = null; }
      clear(container);
      if (!window.MgReplay || typeof window.MgReplay.mount !== "function") {
        recordError("replay_viewer.js did not load (no MgReplay)");
        replayMessage("the replay viewer is not available", true);
        return;
      }
      state.replay = window.MgReplay.mount(container, trajectory, {autoplay: true});
      watchReplayFrames(container);
      replayMessage("", false);
    }, function (err) {
      if (state.replayId !== id) return;
      replayMessage("replay of #" + id + ": " + err.message, true);
    });
  }

  // Test hook: body[data-replay-frame-changes] counts how often the
  // viewer's data-replay-frame changed since the replay was mounted.
  function watchReplayFrames(container) {
    if (state.replayObserver) state.replayObserver.disconnect();
    var changes = 0, last = container.dataset.replayFrame;
    document.body.dataset.replayFrameChanges = "0";
    state.replayObserver = new MutationObserver(function () {
      var now = container.dataset.replayFrame;
      if (now === undefined || now === last) return;
      last = now;
      document.body.dataset.replayFrameChanges = String(++changes);
    });
    state.replayObserver.observe(container, {attributes: true, attributeFilter: ["data-replay-frame"]});
  }

  function closeReplay() {
    if (state.replayObserver) { state.replayObserver.disconnect(); state.replayObserver = null; }
    state.replayId = null;
    if (state.replay) { state.replay.destroy(); state.replay = null; }
    clear(document.getElementById("mg-replay"));
    replayMessage("", false);
    document.getElementById("mg-replay-overlay").hidden = true;
    var u = new URL(window.location.href);
    u.searchParams.delete("replay");
    window.history.replaceState(null, "", u.toString());
  }

  function wireReplayControls() {
    document.getElementById("mg-replay-close").addEventListener("click", closeReplay);
    document.getElementById("mg-replay-overlay").addEventListener("click", function (e) {
      if (e.target === e.currentTarget) closeReplay();
    });
    document.addEventListener("keydown", function (e) {
      if (e.key === "Escape" && !document.getElementById("mg-replay-overlay").hidden) closeReplay();
    });
    document.getElementById("mg-replay-form").addEventListener("submit", function (e) {
      e.preventDefault();
      openReplay(document.getElementById("mg-replay-id").value, "");
    });
    document.getElementById("mg-experiment-select").addEventListener("change", function (e) {
      state.experiment = Number(e.target.value);
      state.graphKey = "";
      var u = new URL(window.location.href);
      u.searchParams.set("experiment", e.target.value);
      window.history.replaceState(null, "", u.toString());
      refresh();
    });
  }

  // ---- the refresh loop
  var refreshing = false, drawn = 0;
  function refresh() {
    if (refreshing) return Promise.resolve();
    refreshing = true;
    return fetchJson("/api/status").then(function (status) {
      state.status = status;
      var exp = chooseExperiment(status);
      drawSelector(status, exp);
      drawWorkers(status.workers);
      var body = document.body;
      if (!exp) {
        body.dataset.grounds = "0";
        body.dataset.pools = "0";
        clear(document.getElementById("mg-graph"));
        document.getElementById("mg-graph").appendChild(el("div", {"class": "mg-empty",
                                                                  text: "no experiment in this database yet"}));
        body.dataset.ready = "1";
        return;
      }
      body.dataset.experiment = String(exp.id);
      body.dataset.grounds = String((exp.grounds || []).length);
      body.dataset.pools = String((exp.pools || []).length);
      drawGraph(exp);
      drawPools(exp);
      return drawCharts(exp).then(function () { body.dataset.ready = "1"; });
    }).then(function () {
      document.body.dataset.drawn = String(++drawn);
      setConnection("updated " + new Date().toLocaleTimeString(), false);
    }, function (err) {
      setConnection("cannot reach the coordinator: " + err.message, true);
    }).then(function () { refreshing = false; });
  }

  document.addEventListener("DOMContentLoaded", function () {
    document.getElementById("mg-errors").textContent = JSON.stringify(errors);
    document.body.dataset.errors = String(errors.length);
    wireReplayControls();
    refresh();
    window.setInterval(refresh, kRefreshMs);
    if (params.has("replay")) openReplay(params.get("replay"), "");
  });
})();
