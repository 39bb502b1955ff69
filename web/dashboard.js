// The dashboard page (dashboard.html), served by coordinator/dashboard.
// Reads /api/groups every 2 s and draws: the topology graph (SVG) with one
// node per ground group (the instances of one ground name: a single
// ground's box, or a group's replica summary) and per pool, one Chart.js
// chart per group (a single ground's best and mean from /api/curve, a
// group's median and range of its replicas' best from /api/group-curve),
// the pools with their members, the workers, and a replay panel
// (/api/replay into MgReplay.mount from replay_viewer.js). Clicking a
// group opens its replicas (/api/group, fetched only while it is open): a
// table, and the chosen replica's curve. What the page fetches grows with
// the number of ground names, not of instances.
//
// URL parameters: ?experiment=ID shows that experiment (default: the
// latest running one, else the latest); ?group=NAME opens that group's
// replicas; ?replay=ID opens that individual's replay on load.
//
// Test hooks in the DOM: body[data-ready="1"] once the first status is
// drawn; body[data-drawn] counts the refreshes drawn completely (groups
// fetched, graph, pools and workers drawn, every changed curve fetched and
// its chart updated, the open group's table and replica curve too), so a
// test waits for data-drawn to pass a value it has seen;
// body[data-first-draw-ms] (since navigation) and [data-draw-ms] (the
// latest refresh) time the drawing; body[data-grounds] (instances),
// [data-groups], [data-pools] of the shown experiment; the graph's
// svg[data-nodes] (groups + pools) and [data-edges], its nodes
// g.mg-node[data-kind="ground"|"group"|"pool"][data-name][data-instances];
// .mg-chart[data-group][data-curve-points] per group (with [data-ground]
// for a group of one); the open group's #mg-group[data-group][data-replicas]
// (rows drawn; [data-open-ms]: from the click to the first table), its
// rows tr.mg-replica-row[data-ground] and the chosen
// replica's #mg-replica-chart[data-ground][data-curve-points];
// body[data-errors] and the hidden #mg-errors (JSON list) collect window
// errors, unhandled rejections and console.error calls;
// body[data-replay-frame-changes] counts the replay viewer's frame changes
// (#mg-replay[data-replay-frame]); body[data-evaluation] is the shown
// experiment's evaluation mode ("physics", "stand_in"), and #mg-stand-in
// is visible for "stand_in".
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
    status: null,    // the latest /api/groups
    exp: null,       // its experiment shown
    charts: {},      // "experiment:group name" -> {chart, box, head, single, moved}
    graphKey: "",
    group: null,     // the open group: {name, data (/api/group), replica (ground id), ...}
    replicaChart: null,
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

  // ---- topology graph: one node per ground group (the instances of one
  // ground name) and per pool
  var kGroundW = 260, kGroundH = 66, kGroupH = 100, kPoolW = 176, kPoolH = 54, kRowGap = 18, kColGap = 130,
      kTop = 34;

  function isSingle(group) { return group.instances === 1 && group.ground; }
  function kindText(item) {
    return (item.task || "?") + (item.vision && item.vision.length ? " · " + item.vision.join(",") : "");
  }
  // "3 running · 112 finished": the states that have replicas, in kStates order.
  function stateCounts(group) {
    return kStates.filter(function (s) { return (group.states || {})[s] > 0; })
                  .map(function (s) { return {state: s, count: group.states[s]}; });
  }
  function stateCountText(group) {
    return stateCounts(group).map(function (c) { return c.count + " " + c.state; }).join(" · ");
  }

  function layout(exp) {
    var tier1 = [], tier2 = [];
    (exp.groups || []).forEach(function (g) { ((g.tier || 1) >= 2 ? tier2 : tier1).push(g); });
    var pools = exp.pools || [];
    var columns = [{title: "Tier 1", items: tier1, w: kGroundW, kind: "group"}];
    if (pools.length) columns.push({title: "Pools", items: pools, w: kPoolW, kind: "pool"});
    if (tier2.length) columns.push({title: "Tier 2", items: tier2, w: kGroundW, kind: "group"});
    function heightOf(c, item) { return c.kind === "pool" ? kPoolH : (isSingle(item) ? kGroundH : kGroupH); }
    var heights = columns.map(function (c) {
      return c.items.reduce(function (sum, item) { return sum + heightOf(c, item) + kRowGap; }, 0) - kRowGap;
    });
    var height = Math.max.apply(null, heights.concat([kGroundH]));
    var x = 12, nodes = {};
    columns.forEach(function (c, ci) {
      var y = kTop + (height - heights[ci]) / 2;
      c.x = x;
      c.items.forEach(function (item) {
        var h = heightOf(c, item);
        nodes[c.kind + ":" + item.name] = {x: x, y: y, w: c.w, h: h, item: item, kind: c.kind};
        y += h + kRowGap;
      });
      x += c.w + kColGap;
    });
    return {columns: columns, nodes: nodes, width: x - kColGap + 12, height: kTop + height + 12};
  }

  function edge(layer, from, to, label, seed) {
    // Left to right as a rule; a group that promotes into a pool in an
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

  function progressBar(node, n, frac, colour) {
    node.appendChild(svg("rect", {x: 0, y: n.h - 4, width: n.w, height: 4, rx: 2, fill: "#dfe4ec"}));
    node.appendChild(svg("rect", {x: 0, y: n.h - 4, width: n.w * frac, height: 4, rx: 2, fill: colour}));
  }
  function fraction(done, total) { return total > 0 ? Math.min(1, done / total) : 0; }

  // A group of one instance: that ground, as a box of its own.
  function groundNode(n) {
    var g = n.item.ground, st = stateOf(g.state);
    var total = g.tournaments_total || 0, done = g.tournaments_done || 0;
    var node = svg("g", {"class": "mg-node" + (g.best_individual ? " mg-clickable" : ""), "data-kind": "ground",
                         "data-state": st, "data-label": g.label, "data-name": n.item.name, "data-instances": "1",
                         transform: "translate(" + n.x + "," + n.y + ")"});
    node.appendChild(svg("rect", {"class": "mg-box", width: n.w, height: n.h, rx: 8,
                                  fill: kStateFill[st], stroke: kStateColour[st]}));
    node.appendChild(svg("text", {"class": "mg-title", x: 10, y: 18, text: g.label}));
    node.appendChild(svg("text", {"class": "mg-detail", x: n.w - 10, y: 18, "text-anchor": "end", text: kindText(g)}));
    node.appendChild(svg("text", {x: 10, y: 37, text: done + "/" + total + " tournaments · " + st}));
    node.appendChild(svg("text", {"class": "mg-detail", x: 10, y: 54,
                                  text: "best " + fmt(g.best) + " · mean " + fmt(g.mean)}));
    progressBar(node, n, fraction(done, total), kStateColour[st]);
    if (g.best_individual) {
      node.appendChild(svg("title", {text: "click: replay the best individual (#" + g.best_individual + ")"}));
      node.addEventListener("click", function () { openReplay(g.best_individual, g.label + " best"); });
    }
    return node;
  }

  // A group of several instances: its replica summary; a click opens its replicas.
  function groupNode(n) {
    var g = n.item, st = stateOf(g.state);
    var node = svg("g", {"class": "mg-node mg-clickable mg-group" + (state.group && state.group.name === g.name ? " mg-open" : ""),
                         "data-kind": "group", "data-state": st, "data-name": g.name,
                         "data-instances": String(g.instances), transform: "translate(" + n.x + "," + n.y + ")"});
    node.appendChild(svg("rect", {"class": "mg-box", width: n.w, height: n.h, rx: 8,
                                  fill: kStateFill[st], stroke: kStateColour[st]}));
    // A name and its kind on lines of their own: setting names are long.
    var title = svg("text", {"class": "mg-title", x: 10, y: 18}, [g.name]);
    title.appendChild(svg("tspan", {"class": "mg-count", text: " ×" + g.instances}));
    node.appendChild(title);
    node.appendChild(svg("text", {"class": "mg-detail", x: 10, y: 35, text: kindText(g)}));
    var counts = svg("text", {x: 10, y: 52});
    stateCounts(g).forEach(function (c, i) {
      counts.appendChild(svg("tspan", {"class": "mg-state-svg-" + c.state, text: (i ? " · " : "") + c.count + " " + c.state}));
    });
    node.appendChild(counts);
    node.appendChild(svg("text", {x: 10, y: 69, text: (g.tournaments_done || 0) + "/" + (g.tournaments_total || 0) +
                                                      " tournaments"}));
    node.appendChild(svg("text", {"class": "mg-detail", x: 10, y: 86,
                                  text: "best " + fmt(g.best) + " · median " + fmt(g.median) +
                                        " (" + (g.with_best || 0) + " runs)"}));
    progressBar(node, n, fraction(g.tournaments_done || 0, g.tournaments_total || 0), kStateColour[st]);
    node.appendChild(svg("title", {text: "click: the " + g.instances + " replicas of " + g.name}));
    node.addEventListener("click", function () { openGroup(g.name); });
    return node;
  }

  function poolNode(n, exp) {
    var p = n.item, members = (p.members || []).length;
    var seeded = (exp.groups || []).reduce(function (sum, g) {
      return sum + (g.source_pool === p.name ? (g.seeded || 0) : 0);
    }, 0);
    var node = svg("g", {"class": "mg-node", "data-kind": "pool", "data-label": p.name, "data-name": p.name,
                         transform: "translate(" + n.x + "," + n.y + ")"});
    node.appendChild(svg("rect", {"class": "mg-box", width: n.w, height: n.h, rx: n.h / 2,
                                  fill: "#f6f0fd", stroke: "#8a63d2"}));
    node.appendChild(svg("text", {"class": "mg-title", x: n.w / 2, y: 22, "text-anchor": "middle", text: p.name}));
    node.appendChild(svg("text", {"class": "mg-detail", x: n.w / 2, y: 40, "text-anchor": "middle",
                                  text: members + " members · seeds " + seeded}));
    return node;
  }

  function plural(n, word) { return n + " " + word + (n === 1 ? "" : "s"); }

  // The edges of one group: into the pool it promotes to, from the pool it is seeded from.
  function groupEdges(layer, L, g) {
    var self = L.nodes["group:" + g.name], count = 0;
    if (g.promotion_pool && L.nodes["pool:" + g.promotion_pool]) {
      edge(layer, self, L.nodes["pool:" + g.promotion_pool], plural(g.promotions || 0, "promotion"), false);
      ++count;
    }
    if (g.source_pool && L.nodes["pool:" + g.source_pool]) {
      var label = "seed";
      if (isSingle(g)) {
        if (g.ground.seed_individual) label = "seed #" + g.ground.seed_individual.individual;
      } else if (g.seeded) {
        label = plural(g.seeded, "seed");
      }
      edge(layer, L.nodes["pool:" + g.source_pool], self, label, true);
      ++count;
    }
    return count;
  }

  function drawGraph(exp) {
    var host = document.getElementById("mg-graph");
    var key = JSON.stringify([exp.id, exp.groups, exp.pools, state.group ? state.group.name : ""]);
    if (key === state.graphKey) return;
    state.graphKey = key;
    var L = layout(exp);
    var root = svg("svg", {viewBox: "0 0 " + L.width + " " + L.height, width: L.width, height: L.height,
                           "data-nodes": String(Object.keys(L.nodes).length)});
    root.style.maxWidth = L.width + "px";
    root.appendChild(svg("defs", {}, [svg("marker", {id: "mg-arrow", viewBox: "0 0 10 10", refX: 9, refY: 5,
                                                     markerWidth: 7, markerHeight: 7, orient: "auto"},
                                              [svg("path", {d: "M0,0 L10,5 L0,10 z", fill: "#8d97a8"})])]));
    L.columns.forEach(function (c) {
      root.appendChild(svg("text", {"class": "mg-column-title", x: c.x + c.w / 2, y: 16, "text-anchor": "middle",
                                    text: c.title}));
    });
    var edges = svg("g", {}), nodes = svg("g", {}), edgeCount = 0;
    (exp.groups || []).forEach(function (g) { edgeCount += groupEdges(edges, L, g); });
    root.setAttribute("data-edges", String(edgeCount));
    Object.keys(L.nodes).forEach(function (k) {
      var n = L.nodes[k];
      nodes.appendChild(n.kind === "pool" ? poolNode(n, exp) : (isSingle(n.item) ? groundNode(n) : groupNode(n)));
    });
    root.appendChild(edges);
    root.appendChild(nodes);
    clear(host);
    host.appendChild(root);
  }

  // ---- fitness charts: one per group; a group of one instance shows its
  // ground's curve, a larger group its summary curve (/api/group-curve)
  function chartOptions() {
    return {
      animation: false,
      responsive: true,
      maintainAspectRatio: false,
      parsing: false,
      normalized: true,
      interaction: {mode: "index", intersect: false},
      plugins: {legend: {position: "top", align: "end",
                         labels: {boxWidth: 14, font: {size: 11},
                                  filter: function (item) { return item.text !== ""; }}}},
      scales: {
        x: {type: "linear", min: 0, title: {display: true, text: "tournaments"}, ticks: {font: {size: 10}}},
        y: {title: {display: true, text: "fitness"}, ticks: {font: {size: 10}}}
      }
    };
  }
  function line(label, colour, extra) {
    var d = {label: label, data: [], borderColor: colour, backgroundColor: colour, borderWidth: 2, pointRadius: 0,
             tension: 0.15, spanGaps: true};
    Object.keys(extra || {}).forEach(function (k) { d[k] = extra[k]; });
    return d;
  }
  function groundDatasets() {
    return [line("best", "#2f6fdb"), line("mean", "#e08a1e", {borderWidth: 1.5, borderDash: [5, 3]})];
  }
  // Chart.js fills the band between the range's top (dataset 0) and bottom
  // (dataset 1, fill "-1"); the bottom has no legend entry of its own.
  function groupDatasets() {
    return [line("best: range", "rgba(47,111,219,0.35)", {borderWidth: 1, backgroundColor: "rgba(47,111,219,0.14)"}),
            line("", "rgba(47,111,219,0.35)", {borderWidth: 1, fill: "-1", backgroundColor: "rgba(47,111,219,0.14)"}),
            line("best: median", "#2f6fdb"),
            line("mean: median", "#e08a1e", {borderWidth: 1.5, borderDash: [5, 3]})];
  }
  function makeChart(canvas, datasets) {
    if (!window.Chart) {
      recordError("Chart.js did not load");
      return null;
    }
    return new window.Chart(canvas.getContext("2d"), {type: "line", data: {datasets: datasets}, options: chartOptions()});
  }
  function chartBox(attrs, host) {
    var canvas = el("canvas");
    var head = el("div", {"class": "mg-chart-head"}, [
      el("span", {"class": "mg-title"}), el("span", {"class": "mg-detail"}), el("span", {"class": "mg-state"})]);
    attrs["class"] = "mg-chart";
    attrs["data-curve-points"] = "0";
    var box = el("div", attrs, [head, el("div", {"class": "mg-chart-canvas"}, [canvas])]);
    host.appendChild(box);
    return {box: box, head: head, canvas: canvas};
  }
  function setHead(head, title, detail, stateText, st) {
    head.children[0].textContent = title;
    head.children[1].textContent = detail;
    head.children[2].textContent = stateText;
    head.children[2].className = "mg-state mg-state-text-" + st;
  }
  function plot(chart, points, fields, total) {
    if (!chart) return;
    fields.forEach(function (f, i) {
      chart.data.datasets[i].data = points.map(function (p) { return {x: p.tournaments, y: p[f]}; });
    });
    chart.options.scales.x.max = Math.max(total || 0, 1);
    chart.update("none");
  }

  function chartFor(exp, g) {
    var key = exp.id + ":" + g.name;
    var entry = state.charts[key];
    if (entry) return entry;
    var single = isSingle(g);
    var attrs = {"data-group": g.name, "data-instances": String(g.instances)};
    if (single) attrs["data-ground"] = g.ground.id;
    var parts = chartBox(attrs, document.getElementById("mg-charts"));
    entry = {key: key, single: single, box: parts.box, head: parts.head, moved: "",
             chart: makeChart(parts.canvas, single ? groundDatasets() : groupDatasets())};
    state.charts[key] = entry;
    return entry;
  }

  function updateChartHead(entry, g) {
    var st = stateOf(isSingle(g) ? g.ground.state : g.state);
    if (isSingle(g)) {
      var s = g.ground;
      setHead(entry.head, s.label, kindText(s) + " · best " + fmt(s.best) + " · mean " + fmt(s.mean),
              (s.tournaments_done || 0) + "/" + (s.tournaments_total || 0) + " " + st, st);
    } else {
      setHead(entry.head, g.name + " ×" + g.instances,
              kindText(g) + " · best " + fmt(g.best) + " · median " + fmt(g.median),
              (g.tournaments_done || 0) + "/" + (g.tournaments_total || 0) + " · " + stateCountText(g), st);
    }
  }

  function refreshChart(exp, g, entry) {
    if (entry.single) {
      return fetchJson("/api/curve?ground=" + encodeURIComponent(g.ground.id)).then(function (curve) {
        var pts = curve.points || [];
        plot(entry.chart, pts, ["best", "mean"], curve.tournaments_total);
        entry.box.dataset.curvePoints = String(pts.length);
      });
    }
    return fetchJson("/api/group-curve?experiment=" + exp.id + "&name=" + encodeURIComponent(g.name)).then(function (c) {
      var pts = c.points || [];
      plot(entry.chart, pts, ["best_max", "best_min", "best_median", "mean_median"], c.tournaments_total);
      entry.box.dataset.curvePoints = String(pts.length);
    });
  }

  function drawCharts(exp) {
    var wanted = {}, jobs = [];
    (exp.groups || []).forEach(function (g) {
      var entry = chartFor(exp, g);
      wanted[entry.key] = true;
      updateChartHead(entry, g);
      // Refetch while the group moves, and once more after it stops.
      var moved = JSON.stringify([g.tournaments_done, g.states]);
      if (entry.moved !== moved) {
        entry.moved = moved;
        jobs.push(refreshChart(exp, g, entry));
      }
    });
    Object.keys(state.charts).forEach(function (key) {
      if (wanted[key]) return;
      var entry = state.charts[key];
      if (entry.chart) entry.chart.destroy();
      entry.box.remove();
      delete state.charts[key];
    });
    return Promise.all(jobs);
  }

  // ---- a group's replicas (/api/group), on demand: a table, and the
  // curve of the replica chosen in it
  var kReplicaColumns = [
    {key: "replica", title: "replica"}, {key: "state", title: "state"},
    {key: "tournaments_done", title: "tournaments", num: true}, {key: "best", title: "best", num: true},
    {key: "mean", title: "mean", num: true}, {key: "best_individual", title: "best individual"}];

  function openGroup(name) {
    if (state.group && state.group.name === name) {  // a second click closes it
      closeGroup();
      return Promise.resolve();
    }
    closeGroupChart();
    state.group = {name: name, key: "", data: null, replica: null, moved: "", sort: "replica", desc: false,
                   opened: performance.now()};
    var u = new URL(window.location.href);
    u.searchParams.set("group", name);
    window.history.replaceState(null, "", u.toString());
    var card = document.getElementById("mg-group-card");
    card.hidden = false;
    document.getElementById("mg-group-title").textContent = "Replicas of " + name;
    clear(document.getElementById("mg-group"));
    document.getElementById("mg-group").dataset.group = name;
    document.getElementById("mg-group").dataset.replicas = "0";
    state.graphKey = "";  // the open group is marked in the graph
    if (state.exp) drawGraph(state.exp);
    card.scrollIntoView({block: "start"});
    return state.exp ? refreshGroup(state.exp) : Promise.resolve();
  }

  function closeGroupChart() {
    if (state.replicaChart && state.replicaChart.chart) state.replicaChart.chart.destroy();
    state.replicaChart = null;
    clear(document.getElementById("mg-replica"));
  }

  function closeGroup() {
    closeGroupChart();
    state.group = null;
    document.getElementById("mg-group-card").hidden = true;
    var u = new URL(window.location.href);
    u.searchParams.delete("group");
    window.history.replaceState(null, "", u.toString());
    state.graphKey = "";
    if (state.exp) drawGraph(state.exp);
  }

  function groupMessage(text, isError) {
    var m = document.getElementById("mg-group-message");
    m.textContent = text;
    m.className = "mg-message" + (isError ? " mg-error" : "");
  }

  // Fetches the open group's replicas, redraws its table when they changed
  // and the chosen replica's curve when it moved.
  function refreshGroup(exp) {
    var open = state.group;
    if (!open) return Promise.resolve();
    return fetchJson("/api/group?experiment=" + exp.id + "&name=" + encodeURIComponent(open.name)).then(function (doc) {
      if (state.group !== open) return;  // closed or replaced meanwhile
      open.data = doc;
      groupMessage("", false);
      document.getElementById("mg-group-sub").textContent =
          doc.group.instances + " instances · " + stateCountText(doc.group) +
          " · click a row for its curve, an id to replay it";
      if (open.replica === null) open.replica = bestReplica(doc);
      drawReplicaTable(open);
      return refreshReplicaCurve(open);
    }, function (err) {
      if (state.group !== open) return;
      groupMessage("replicas of " + open.name + ": " + err.message, true);
    });
  }

  // The id of the replica with the highest best now (else the first).
  function bestReplica(doc) {
    var best = null;
    (doc.replicas || []).forEach(function (r) {
      if (best === null || (typeof r.best === "number" && (typeof best.best !== "number" || r.best > best.best))) best = r;
    });
    return best ? best.id : null;
  }

  function sortedReplicas(open) {
    var rows = (open.data.replicas || []).slice();
    var key = open.sort, sign = open.desc ? -1 : 1;
    rows.sort(function (a, b) {
      var x = a[key], y = b[key];
      if (x === y) return a.replica - b.replica;
      if (x === null || x === undefined) return 1;  // unknown last, either way
      if (y === null || y === undefined) return -1;
      return (x < y ? -1 : 1) * sign;
    });
    return rows;
  }

  function replicaCell(r, c) {
    if (c.key === "replica") return el("td", {text: r.label});
    if (c.key === "state") return el("td", {"class": "mg-state-text-" + stateOf(r.state), text: r.state, title: r.message || null});
    if (c.key === "tournaments_done") return el("td", {"class": "mg-num", text: r.tournaments_done + "/" + r.tournaments_total});
    if (c.key === "best_individual") return el("td", {}, [individualLink(r.best_individual, r.label + " best")]);
    return el("td", {"class": "mg-num", text: fmt(r[c.key])});
  }

  function drawReplicaTable(open) {
    var host = document.getElementById("mg-group");
    var key = JSON.stringify([open.data.replicas, open.sort, open.desc, open.replica]);
    if (key === open.key) return;
    open.key = key;
    var head = el("tr", {}, kReplicaColumns.map(function (c) {
      var arrow = open.sort === c.key ? (open.desc ? " ▼" : " ▲") : "";
      return el("th", {"class": "mg-sortable" + (c.num ? " mg-num" : ""), text: c.title + arrow, "data-sort": c.key,
                       onclick: function () {
                         open.desc = open.sort === c.key ? !open.desc : (c.key === "best" || c.key === "mean");
                         open.sort = c.key;
                         drawReplicaTable(open);
                       }});
    }));
    var rows = sortedReplicas(open).map(function (r) {
      return el("tr", {"class": "mg-replica-row" + (r.id === open.replica ? " mg-selected" : ""), "data-ground": r.id,
                       "data-state": stateOf(r.state),
                       onclick: function (e) {
                         if (e.target.closest("a")) return;  // the replay link
                         selectReplica(open, r.id);
                       }}, kReplicaColumns.map(function (c) { return replicaCell(r, c); }));
    });
    clear(host);
    host.appendChild(el("table", {}, [el("thead", {}, [head]), el("tbody", {}, rows)]));
    host.dataset.replicas = String(rows.length);
    if (open.opened) {  // test hook: from the click to the first table
      host.dataset.openMs = String(Math.round(performance.now() - open.opened));
      open.opened = 0;
    }
  }

  function selectReplica(open, id) {
    if (open.replica === id) return Promise.resolve();
    open.replica = id;
    open.moved = "";
    drawReplicaTable(open);
    return refreshReplicaCurve(open);
  }

  function replicaChart() {
    if (state.replicaChart) return state.replicaChart;
    var parts = chartBox({id: "mg-replica-chart"}, document.getElementById("mg-replica"));
    state.replicaChart = {box: parts.box, head: parts.head, chart: makeChart(parts.canvas, groundDatasets())};
    return state.replicaChart;
  }

  function refreshReplicaCurve(open) {
    var r = (open.data.replicas || []).filter(function (x) { return x.id === open.replica; })[0];
    if (!r) return Promise.resolve();
    var entry = replicaChart(), st = stateOf(r.state);
    setHead(entry.head, r.label, "best " + fmt(r.best) + " · mean " + fmt(r.mean),
            r.tournaments_done + "/" + r.tournaments_total + " " + st, st);
    var moved = JSON.stringify([r.id, r.tournaments_done, r.state]);
    if (moved === open.moved) return Promise.resolve();
    open.moved = moved;
    entry.box.dataset.ground = String(r.id);
    entry.box.dataset.curvePoints = "0";
    return fetchJson("/api/curve?ground=" + encodeURIComponent(r.id)).then(function (curve) {
      if (state.group !== open || open.replica !== r.id) return;
      var pts = curve.points || [];
      plot(entry.chart, pts, ["best", "mean"], curve.tournaments_total);
      entry.box.dataset.curvePoints = String(pts.length);
    });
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

  // The messages the coordinator refused, by type and kind (absent when the
  // server is not a coordinator: then nothing is shown).
  function drawRejected(rejected) {
    var host = document.getElementById("mg-rejected");
    clear(host);
    if (!Array.isArray(rejected)) return;
    var total = rejected.reduce(function (n, r) { return n + (Number(r && r.count) || 0); }, 0);
    host.appendChild(el("h3", {text: "Rejected messages"}));
    if (!rejected.length) {
      host.appendChild(el("div", {"class": "mg-empty", "data-rejected": "0", text: "none"}));
      return;
    }
    host.appendChild(el("table", {"data-rejected": total}, [
      el("thead", {}, [el("tr", {}, ["message", "kind", "count"].map(function (k) { return el("th", {text: k}); }))]),
      el("tbody", {}, rejected.map(function (r) {
        return el("tr", {}, [el("td", {text: cellText(r.message).replace(/_/g, " ")}),
                             el("td", {text: cellText(r.kind).replace(/_/g, " ")}),
                             el("td", {"class": "mg-num", text: cellText(r.count)})]);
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
      if (state.group) closeGroup();  // its name belongs to the other experiment
      state.graphKey = "";
      var u = new URL(window.location.href);
      u.searchParams.set("experiment", e.target.value);
      window.history.replaceState(null, "", u.toString());
      refresh();
    });
  }

  // ---- the refresh loop
  var refreshing = false, drawn = 0;
  function drawEmpty() {
    var body = document.body;
    body.dataset.grounds = "0";
    body.dataset.groups = "0";
    body.dataset.pools = "0";
    clear(document.getElementById("mg-graph"));
    document.getElementById("mg-graph").appendChild(el("div", {"class": "mg-empty",
                                                              text: "no experiment in this database yet"}));
  }
  function refresh() {
    if (refreshing) return Promise.resolve();
    refreshing = true;
    var started = performance.now();
    return fetchJson("/api/groups").then(function (doc) {
      state.status = doc;
      var exp = chooseExperiment(doc);
      drawSelector(doc, exp);
      drawWorkers(doc.workers);
      drawRejected(doc.rejected);
      state.exp = exp;
      var body = document.body;
      if (!exp) {
        drawEmpty();
        body.dataset.ready = "1";
        return;
      }
      body.dataset.experiment = String(exp.id);
      body.dataset.grounds = String(exp.grounds || 0);
      body.dataset.groups = String((exp.groups || []).length);
      body.dataset.pools = String((exp.pools || []).length);
      drawGraph(exp);
      drawPools(exp);
      return Promise.all([drawCharts(exp), refreshGroup(exp)]).then(function () { body.dataset.ready = "1"; });
    }).then(function () {
      var body = document.body;
      body.dataset.drawMs = String(Math.round(performance.now() - started));
      if (!drawn) body.dataset.firstDrawMs = String(Math.round(performance.now()));
      body.dataset.drawn = String(++drawn);
      setConnection("updated " + new Date().toLocaleTimeString(), false);
    }, function (err) {
      setConnection("cannot reach the coordinator: " + err.message, true);
    }).then(function () { refreshing = false; });
  }

  document.addEventListener("DOMContentLoaded", function () {
    document.getElementById("mg-errors").textContent = JSON.stringify(errors);
    document.body.dataset.errors = String(errors.length);
    wireReplayControls();
    document.getElementById("mg-group-close").addEventListener("click", closeGroup);
    if (params.has("group")) openGroup(params.get("group"));
    refresh();
    window.setInterval(refresh, kRefreshMs);
    if (params.has("replay")) openReplay(params.get("replay"), "");
  });
})();
