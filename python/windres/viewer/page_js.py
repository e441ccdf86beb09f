"""The viewer page's own JavaScript: it turns the compact scene (millimetre integers, one state digit
per drone and frame) into plotly traces and animation frames in the browser, so the file carries
each number once. `#frame=K` in the address opens the page at frame K."""

VIEWER_JS = r"""
(function () {
  const S = WINDRES_SCENE;
  const n = S.n, F = S.times.length;
  const mm = (v) => (v === null ? null : v / 1000);
  const COLORS = ["#9e9e9e", "#1f77b4", "#2ca02c"];
  const SCALE = [[0, COLORS[0]], [0.333, COLORS[0]], [0.333, COLORS[1]], [0.666, COLORS[1]],
                 [0.666, COLORS[2]], [1, COLORS[2]]];
  function axis(flat, a) {
    const out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = flat[3 * i + a] / 1000;
    return out;
  }
  function states(k) {
    const s = S.states[k], out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = +s[i];
    return out;
  }
  function hover(k) {
    const s = S.states[k], out = new Array(n);
    for (let i = 0; i < n; i++) {
      out[i] = "drone " + i + ": " + S.state_names[+s[i]] +
        (S.deviation ? "<br>deviation " + (S.deviation[k][i] / 1000).toFixed(3) + " m" : "");
    }
    return out;
  }
  function droneFrame(k) {
    const p = S.positions[k];
    return {x: axis(p, 0), y: axis(p, 1), z: axis(p, 2), text: hover(k),
            marker: {size: S.marker_size, color: states(k), cmin: 0, cmax: 2, colorscale: SCALE}};
  }
  function plannedFrame(k) { const p = S.planned[k]; return {x: axis(p, 0), y: axis(p, 1), z: axis(p, 2)}; }
  function lines(polylines) {
    const x = [], y = [], z = [];
    for (const flat of polylines) {
      for (let j = 0; j < flat.length; j += 3) {
        x.push(flat[j] / 1000); y.push(flat[j + 1] / 1000); z.push(flat[j + 2] / 1000);
      }
      x.push(null); y.push(null); z.push(null);
    }
    return {x: x, y: y, z: z};
  }
  const match = /frame=(\d+)/.exec(window.location.hash);
  const start = match ? Math.min(+match[1], F - 1) : 0;
  const traces = [];
  const tracks = lines(S.tracks);
  traces.push({type: "scatter3d", mode: "lines", name: "flights", x: tracks.x, y: tracks.y, z: tracks.z,
               visible: n > 200 ? "legendonly" : true,  // a thousand lines hide the drones
               line: {color: "rgba(80,80,80,0.55)", width: 2}, hoverinfo: "skip"});
  traces.push({type: "scatter3d", mode: "markers", name: "goals", visible: "legendonly",
               x: S.goals.map((g) => g[0] / 1000), y: S.goals.map((g) => g[1] / 1000),
               z: S.goals.map((g) => g[2] / 1000),
               marker: {symbol: "x", size: 2, color: "#555"}, hoverinfo: "skip"});
  for (const group of S.markers) {
    traces.push({type: "scatter3d", mode: "markers", name: group.name, x: group.x.map(mm), y: group.y.map(mm),
                 z: group.z.map(mm), text: group.text, hoverinfo: "text",
                 marker: {symbol: "diamond", size: 6, color: group.color, line: {color: "#000", width: 1}}});
  }
  const near = lines(S.approaches.map((a) => a.segment));
  traces.push({type: "scatter3d", mode: "lines+markers", name: "closest approaches", x: near.x, y: near.y, z: near.z,
               text: S.approaches.flatMap((a) => [a.text, a.text, ""]), hoverinfo: "text",
               line: {color: "#ff7f0e", width: 6}, marker: {size: 3, color: "#ff7f0e"}});
  for (let s = 0; s < 3; s++) {  // legend entries of the state colours
    traces.push({type: "scatter3d", mode: "markers", name: S.state_names[s], x: [null], y: [null], z: [null],
                 marker: {size: 6, color: COLORS[s]}, hoverinfo: "skip"});
  }
  const animated = [];
  if (S.planned) {
    const p = plannedFrame(start);
    animated.push(traces.length);
    traces.push({type: "scatter3d", mode: "markers", name: "planned position", x: p.x, y: p.y, z: p.z,
                 marker: {size: 2, color: "rgba(0,0,0,0.5)", symbol: "circle-open"}, hoverinfo: "skip"});
  }
  animated.push(traces.length);
  traces.push(Object.assign({type: "scatter3d", mode: "markers", name: "drones", hoverinfo: "text", showlegend: false},
                            droneFrame(start)));
  const frames = [];
  for (let k = 0; k < F; k++) {
    const data = S.planned ? [plannedFrame(k), droneFrame(k)] : [droneFrame(k)];
    frames.push({name: String(k), data: data, traces: animated});
  }
  const still = {mode: "immediate", frame: {duration: 0, redraw: true}, transition: {duration: 0}};
  const steps = S.times.map((t, k) => ({label: t.toFixed(1), method: "animate", args: [[String(k)], still]}));
  const layout = {
    title: {text: S.title, x: 0.02}, margin: {l: 0, r: 0, t: 40, b: 0}, showlegend: true,
    legend: {x: 0.01, y: 0.95}, uirevision: "keep",
    scene: {aspectmode: "data", xaxis: {title: "x [m]"}, yaxis: {title: "y [m]"}, zaxis: {title: "z [m]"}},
    updatemenus: [{type: "buttons", direction: "left", x: 0.02, y: 0.02, xanchor: "left", yanchor: "bottom",
      buttons: [
        {label: "play", method: "animate",
         args: [null, {mode: "immediate", fromcurrent: true, frame: {duration: S.frame_ms, redraw: true},
                       transition: {duration: 0}}]},
        {label: "pause", method: "animate", args: [[null], still]}]}],
    sliders: [{active: start, steps: steps, x: 0.15, len: 0.83, y: 0.02, yanchor: "bottom",
               currentvalue: {prefix: "t = ", suffix: " s"}, pad: {t: 0}}],
  };
  const el = document.getElementById("plot");
  Plotly.newPlot(el, traces, layout, {responsive: true}).then(() => Plotly.addFrames(el, frames)).then(() => {
    document.body.setAttribute("data-ready", String(start));
  });
})();
"""
