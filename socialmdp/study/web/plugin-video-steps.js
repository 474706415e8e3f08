/* socialmdp-video-steps: a jsPsych 8 plugin that plays one step-locked stimulus video, pauses it after
 * every step (at the times study.json lists, one frame exactly), asks the question, and resumes.
 *
 * One trial per video. Its data: the video's id, variant, scenario and levels, and `answers`, one per
 * step: {step, pause_time, rt_ms, yellow: {neutral, cooperation, ..., goal}, red: {...}}, the robots
 * named by the colour they had on screen.
 */
var jsPsychVideoSteps = (function (jspsych) {
  "use strict";

  const info = {
    name: "socialmdp-video-steps",
    version: "1.0.0",
    parameters: {
      /** The video as study.json describes it (id, file, fps, pauses, goals, ...). */
      video: { type: jspsych.ParameterType.OBJECT, default: undefined },
      /** URL of the MP4. */
      src: { type: jspsych.ParameterType.STRING, default: undefined },
      /** Position in the participant's list (1-based) and the list's length, for the header. */
      trial_number: { type: jspsych.ParameterType.INT, default: 1 },
      trial_count: { type: jspsych.ParameterType.INT, default: 1 },
      /** The question's wording: {prompt, socials: [{name, label, help}], goal_prompt, goal_labels, scale}. */
      question: { type: jspsych.ParameterType.OBJECT, default: undefined },
    },
    data: {
      video: { type: jspsych.ParameterType.STRING },
      answers: { type: jspsych.ParameterType.OBJECT },
    },
  };

  const ROBOTS = ["yellow", "red"];

  function escapeHtml(text) {
    return String(text).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
  }

  function goalLabel(question, goal) {
    if (question.goal_labels[goal]) return question.goal_labels[goal];
    const [what, where] = goal.split("->").map((part) => part.replace(/_/g, " "));
    return what === "reach" ? `reach the ${where}` : `${what} \u2192 ${where}`;
  }

  function formHtml(video, question) {
    const scale = question.scale;
    const head = ROBOTS.map((r) => `<th class="smdp-robot smdp-${r}"><span class="smdp-swatch"></span>` +
      `${escapeHtml(question.robot_names[r])}</th>`).join("");
    const rows = question.socials.map((s) => {
      const cells = ROBOTS.map((r) => `<td><input type="range" class="smdp-rating" name="${r}:${s.name}"
          min="${scale.min}" max="${scale.max}" step="1" value="${scale.min}"
          aria-label="${escapeHtml(question.robot_names[r] + ": " + s.label)}">
          <output class="smdp-value" for="${r}:${s.name}">${scale.min}</output></td>`).join("");
      return `<tr><th class="smdp-social" title="${escapeHtml(s.help)}">${escapeHtml(s.label)}
          <span class="smdp-help">${escapeHtml(s.help)}</span></th>${cells}</tr>`;
    }).join("");
    const goals = ROBOTS.map((r) => {
      const options = video.goals.map((g) => `<option value="${escapeHtml(g)}">${escapeHtml(goalLabel(question, g))}</option>`).join("");
      return `<td><select class="smdp-goal" name="${r}:goal" aria-label="${escapeHtml(question.robot_names[r] + ": goal")}">
          <option value="">${escapeHtml(question.choose)}</option>${options}</select></td>`;
    }).join("");
    return `<p class="smdp-prompt">${question.prompt}</p>
      <p class="smdp-scale">${escapeHtml(scale.min_label)} = ${scale.min}, ${escapeHtml(scale.max_label)} = ${scale.max}</p>
      <table class="smdp-ratings"><thead><tr><th></th>${head}</tr></thead><tbody>${rows}
      <tr class="smdp-goal-row"><th class="smdp-social">${escapeHtml(question.goal_prompt)}</th>${goals}</tr></tbody></table>
      <p class="smdp-error" role="alert"></p>
      <button type="submit" class="jspsych-btn smdp-continue">${escapeHtml(question.continue)}</button>`;
  }

  class VideoStepsPlugin {
    constructor(jsPsych) {
      this.jsPsych = jsPsych;
    }

    trial(display_element, trial) {
      const video = trial.video;
      const question = trial.question;
      const pauses = video.pauses;
      const frame = 1 / video.fps;
      display_element.innerHTML = `<div class="smdp-trial" data-video="${escapeHtml(video.id)}">
        <p class="smdp-header">${escapeHtml(question.video_word)} ${trial.trial_number} / ${trial.trial_count}</p>
        <div class="smdp-body"><div class="smdp-stage"><video class="smdp-video" muted playsinline preload="auto"
          disablepictureinpicture src="${escapeHtml(trial.src)}"></video>
        <p class="smdp-status" aria-live="polite"></p>
        <button type="button" class="jspsych-btn smdp-play">${escapeHtml(question.play)}</button></div>
        <form class="smdp-question" hidden novalidate>${formHtml(video, question)}</form></div></div>`;
      const el = display_element.querySelector(".smdp-video");
      const status = display_element.querySelector(".smdp-status");
      const play = display_element.querySelector(".smdp-play");
      const form = display_element.querySelector(".smdp-question");
      const error = form.querySelector(".smdp-error");
      const answers = [];
      let next = 0; // index of the next pause
      let asking = false;
      let shownAt = 0;

      form.addEventListener("input", (e) => {
        if (e.target.classList.contains("smdp-rating")) {
          e.target.nextElementSibling.textContent = e.target.value;
        }
      });

      const ask = () => {
        if (asking) return;
        asking = true;
        el.pause();
        el.currentTime = pauses[next]; // the middle of the step's last frame: exactly the state after it
        status.textContent = `${question.after_step} ${next + 1} / ${pauses.length}`;
        error.textContent = "";
        form.hidden = false;
        document.body.dataset.smdpAsking = `${video.id}:${next + 1}`; // for scripted participants (tests)
        shownAt = performance.now();
      };

      const watch = (now, meta) => {
        if (asking || next >= pauses.length) return;
        const t = meta ? meta.mediaTime : el.currentTime;
        if (t >= pauses[next] - frame / 2 - 1e-3) {
          ask();
          return;
        }
        schedule();
      };
      const schedule = () => {
        if (el.requestVideoFrameCallback) el.requestVideoFrameCallback(watch);
        else requestAnimationFrame((now) => watch(now, null));
      };
      el.addEventListener("ended", () => { if (!asking && next < pauses.length) ask(); });

      const resume = () => {
        asking = false;
        delete document.body.dataset.smdpAsking;
        form.hidden = true;
        status.textContent = "";
        el.play().catch((err) => { status.textContent = String(err); });
        schedule();
      };

      play.addEventListener("click", () => {
        play.hidden = true;
        el.currentTime = 0;
        resume();
      });

      form.addEventListener("submit", (e) => {
        e.preventDefault();
        const answer = { step: next + 1, pause_time: pauses[next], rt_ms: Math.round(performance.now() - shownAt) };
        for (const r of ROBOTS) {
          const values = {};
          let total = 0;
          for (const s of question.socials) {
            const v = Number(form.elements[`${r}:${s.name}`].value);
            values[s.name] = v;
            total += v - question.scale.min;
          }
          values.goal = form.elements[`${r}:goal`].value;
          if (total <= 0) {
            error.textContent = `${question.robot_names[r]}: ${question.need_rating}`;
            return;
          }
          if (!values.goal) {
            error.textContent = `${question.robot_names[r]}: ${question.need_goal}`;
            return;
          }
          answer[r] = values;
        }
        answers.push(answer);
        next += 1;
        if (next < pauses.length) {
          resume(); // the ratings stay where they were: the participant revises them at the next step
        } else {
          el.pause();
          delete document.body.dataset.smdpAsking;
          display_element.innerHTML = "";
          this.jsPsych.finishTrial({
            video: video.id, variant: video.variant, scenario: video.scenario, levels: video.levels,
            roles: video.roles, answers: answers,
          });
        }
      });
    }
  }
  VideoStepsPlugin.info = info;
  return VideoStepsPlugin;
})(jsPsychModule);
